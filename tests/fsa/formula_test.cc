#include "fsa/formula.h"

#include <gtest/gtest.h>

#include <random>

#include "fsa/parse.h"
#include "tests/support/brute_force.h"

namespace agrl::fsa {
namespace {

Formula P(const std::string& text) {
  ParseOptions o;
  o.free_atoms = true;
  ParseResult r = Parse(text, o);
  EXPECT_TRUE(r.ok()) << text << "\n" << FormatDiagnostics(Source{"formula", text}, r.errors);
  return r.formula;
}

TEST(Formula, HashConsingMakesEqualTreesIdentical) {
  Formula a = Formula::Predicate("a"), b = Formula::Predicate("b");
  EXPECT_EQ(Formula::And({a, b}), Formula::And({a, b}));
  EXPECT_NE(Formula::And({a, b}), Formula::And({b, a}));  // order is kept, not normalised
  EXPECT_EQ(Formula::And({a, Formula::And({b, a})}), Formula::And({Formula::And({a, b}), a}));
  EXPECT_EQ(Formula::And({a, Formula::And({b, a})}).children().size(), 3u);
  EXPECT_EQ(Formula::Eventually(a).id(), Formula::Eventually(a).id());
  EXPECT_EQ(Expr::Neg(Expr::Number(2)), Expr::Number(-2));
}

TEST(Formula, StateFormulaAndAtoms) {
  Formula f = P("F (red & F (green & F blue)) | red");
  EXPECT_FALSE(f.is_state_formula());
  EXPECT_TRUE(P("!a & (b | c -> d)").is_state_formula());
  std::vector<Formula> atoms = f.Atoms();
  ASSERT_EQ(atoms.size(), 3u);
  EXPECT_EQ(atoms[0].name(), "red");
  EXPECT_EQ(atoms[1].name(), "green");
  EXPECT_EQ(atoms[2].name(), "blue");
}

// Printing then parsing gives the same formula; the printed text is the
// golden minimal-parentheses form.
TEST(Formula, PrintParseRoundTripGolden) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"F (red & F (green & F blue))", "F (red & F (green & F blue))"},
      {"F red & F green & F blue", "F red & F green & F blue"},
      {"(a & b) & c", "a & b & c"},
      {"a | (b | c)", "a | b | c"},
      {"a -> b -> c", "a -> b -> c"},
      {"(a -> b) -> c", "(a -> b) -> c"},
      {"a U b U c", "a U b U c"},
      {"(a U b) U c", "(a U b) U c"},
      {"(F (a & F b)) T c", "F (a & F b) T c"},
      {"a U (b & c)", "a U (b & c)"},
      {"(a U b) & c", "a U b & c"},
      {"!(a & b)", "!(a & b)"},
      {"!!a", "!!a"},
      {"X X a", "X X a"},
      {"F (a | b)", "F (a | b)"},
      {"a & (b | c)", "a & (b | c)"},
      {"(a | b) & c", "(a | b) & c"},
      {"true U false", "true U false"},
      {"dist_red < 0.05", "dist_red < 0.05"},
      {"F dist_red < 0.05 & x >= -1", "F dist_red < 0.05 & x >= -1"},
      {"!(x > 1)", "!(x > 1)"},
      {"(x + y) * 2 <= z / (w - 1)", "(x + y) * 2 <= z / (w - 1)"},
      {"x - (y - z) < 1", "x - (y - z) < 1"},
      {"x - y - z < 1", "x - y - z < 1"},
      {"-x < --y", "-x < --y"},
      {"-(x * y) < 1e-05", "-(x * y) < 1e-05"},
      {"norm(x, y, z) < 0.05", "norm(x, y, z) < 0.05"},
      {"min(abs(x), sqrt(y)) > max(1, 2)", "min(abs(x), sqrt(y)) > max(1, 2)"},
      {"\"F < 1\"", "\"F < 1\""},
      {"\"G\" & a", "\"G\" & a"},
      {"¬c → ◇ (a ∧ ○ b) ∨ d", "!c -> F (a & X b) | d"},
      {"a && b || c => d", "a & b | c -> d"},
      {"0.1 + 0.2 < x", "0.1 + 0.2 < x"},
  };
  for (const auto& [input, golden] : cases) {
    Formula f = P(input);
    ASSERT_FALSE(f.is_null()) << input;
    EXPECT_EQ(f.ToString(), golden) << input;
    EXPECT_EQ(P(f.ToString()), f) << input;
  }
}

TEST(Formula, RandomFormulasRoundTrip) {
  testing::RandomWorld world;
  std::mt19937_64 rng(7);
  ParseOptions o;
  o.predicates = &world.predicates;
  for (int k = 0; k < 3000; ++k) {
    Formula f = testing::RandomFormula(rng, world, 2 + k % 5);
    ParseResult r = Parse(f.ToString(), o);
    ASSERT_TRUE(r.ok()) << f.ToString();
    EXPECT_EQ(r.formula, f) << f.ToString() << " reparsed as " << r.formula.ToString();
  }
}

}  // namespace
}  // namespace agrl::fsa
