#include "fsa/parse.h"

#include <gtest/gtest.h>

namespace agrl::fsa {
namespace {

std::string Diagnose(const std::string& text, const PredicateTable* preds = nullptr,
                     bool free_atoms = true) {
  ParseOptions o;
  o.predicates = preds;
  o.free_atoms = free_atoms;
  ParseResult r = Parse(text, o);
  EXPECT_FALSE(r.ok()) << "expected errors for: " << text;
  EXPECT_TRUE(r.formula.is_null());
  return FormatDiagnostics(Source{"formula", text}, r.errors);
}

// Golden caret diagnostics: malformed and non-co-safe formulas.
TEST(Parse, CaretDiagnosticsGolden) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"F a &",
       "formula:1:6: error: expected a formula after '&', found end of input\n"
       "F a &\n"
       "     ^\n"},
      {"(a & b",
       "formula:1:7: error: expected ')' to close the '(' at 1:1, found end of input\n"
       "(a & b\n"
       "      ^\n"},
      {"a & & b",
       "formula:1:5: error: expected a formula after '&', found '&'\n"
       "a & & b\n"
       "    ^\n"},
      {"G a",
       "formula:1:1: error: 'G' (always) is outside the co-safe fragment: no finite trajectory "
       "can prove that something holds forever\n"
       "G a\n"
       "^\n"},
      {"a R b",
       "formula:1:3: error: 'R' (release) is outside the co-safe fragment: a R b can hold by b "
       "holding forever, which no finite trajectory proves\n"
       "a R b\n"
       "  ^\n"},
      {"a W b",
       "formula:1:3: error: 'W' (weak until) is outside the co-safe fragment: a W b can hold by a "
       "holding forever, which no finite trajectory proves; use 'U'\n"
       "a W b\n"
       "  ^\n"},
      {"a M b",
       "formula:1:3: error: 'M' (strong release) is not in the task language: write b U (a & b) "
       "for a M b\n"
       "a M b\n"
       "  ^\n"},
      {"!F a",
       "formula:1:1: error: '!' over a temporal operator is outside the co-safe fragment: !F p "
       "means \"never p\", which no finite prefix can prove\n"
       "!F a\n"
       "^\n"},
      {"F b & !(a U b)",
       "formula:1:7: error: '!' over a temporal operator is outside the co-safe fragment: !(p U "
       "q) can hold by waiting forever, which no finite prefix can prove\n"
       "F b & !(a U b)\n"
       "      ^\n"},
      {"F a -> F b",
       "formula:1:5: error: the left side of '->' has a temporal operator: p -> q means !p | q, "
       "and '!' over a temporal operator is outside the co-safe fragment\n"
       "F a -> F b\n"
       "    ^~\n"},
      {"dist_red <",
       "formula:1:11: error: expected an expression after '<', found end of input\n"
       "dist_red <\n"
       "          ^\n"},
      {"x < 1 < 2",
       "formula:1:7: error: comparisons cannot be chained: write a < b & b < c\n"
       "x < 1 < 2\n"
       "      ^\n"},
      {"a b",
       "formula:1:3: error: expected an operator (&, |, ->, U, T) or the end of the formula, "
       "found 'b'\n"
       "a b\n"
       "  ^\n"},
      {"F (a U)",
       "formula:1:7: error: expected a formula after 'U', found ')'\n"
       "F (a U)\n"
       "      ^\n"},
      {"F \"dist_red < 0.05",
       "formula:1:3: error: unterminated quoted predicate: expected a closing '\"'\n"
       "F \"dist_red < 0.05\n"
       "  ^~~~~~~~~~~~~~~~\n"},
      {"a $ b",
       "formula:1:3: error: unexpected character '$'\n"
       "a $ b\n"
       "  ^\n"},
      {"F (x + 1)",
       "formula:1:9: error: expected a comparison operator (<, <=, >, >=) after 'x + 1', found "
       "')'\n"
       "F (x + 1)\n"
       "        ^\n"},
      {"min(x) < 1",
       "formula:1:1: error: 'min' takes 2 arguments, got 1\n"
       "min(x) < 1\n"
       "^~~\n"},
      {"a )",
       "formula:1:3: error: unexpected ')' with no matching '('\n"
       "a )\n"
       "  ^\n"},
      {"1.2.3 < x",
       "formula:1:1: error: malformed number '1.2.3'\n"
       "1.2.3 < x\n"
       "^~~~~\n"},
      {"F",
       "formula:1:2: error: expected a formula after 'F', found end of input\n"
       "F\n"
       " ^\n"},
      {"U a",
       "formula:1:1: error: expected a formula, found 'U'\n"
       "U a\n"
       "^\n"},
      {"F (red &\n   F green) &\n   F ",
       "formula:3:6: error: expected a formula after 'F', found end of input\n"
       "   F \n"
       "     ^\n"},
      {"x = 1",
       "formula:1:3: error: '=' is not an operator; use '<=' or '>=' (comparisons are <, <=, >, "
       ">=)\n"
       "x = 1\n"
       "  ^\n"},
      {"◇ (a ∧ □ b)",
       "formula:1:8: error: 'G' (always) is outside the co-safe fragment: no finite trajectory "
       "can prove that something holds forever\n"
       "◇ (a ∧ □ b)\n"
       "       ^\n"},
      {"F x < F",
       "formula:1:7: error: expected an expression, found the operator 'F'; to use a feature "
       "with that name, quote the comparison: \"F < 1\"\n"
       "F x < F\n"
       "      ^\n"},
  };
  ASSERT_GE(cases.size(), 15u);
  for (const auto& [text, golden] : cases) EXPECT_EQ(Diagnose(text), golden) << text;
}

TEST(Parse, ReportsEverySemanticError) {
  std::string d = Diagnose("G a & !F b & c R d");
  EXPECT_NE(d.find("1:1: error: 'G'"), std::string::npos) << d;
  EXPECT_NE(d.find("1:7: error: '!'"), std::string::npos) << d;
  EXPECT_NE(d.find("1:16: error: 'R'"), std::string::npos) << d;
}

TEST(Parse, UnknownPredicatesNamedWithPosition) {
  PredicateTable preds;
  ASSERT_TRUE(preds.Define("red", Source{"task.yaml", "dist_red < 0.05", 3, 8}).empty());
  ASSERT_TRUE(preds.Define("green", Source{"task.yaml", "dist_green < 0.05", 4, 10}).empty());
  EXPECT_EQ(Diagnose("F (red & F gren)", &preds, false),
            "formula:1:12: error: unknown predicate 'gren' (defined: red green)\n"
            "F (red & F gren)\n"
            "           ^~~~\n");
  EXPECT_EQ(Diagnose("F a", nullptr, false),
            "formula:1:3: error: unknown predicate 'a': no predicates are defined; give a "
            "predicates file or write a comparison such as \"a > 0\"\n"
            "F a\n"
            "  ^\n");
}

TEST(Parse, PredicateDefinitionsAreLocatedInTheirFile) {
  PredicateTable preds;
  std::vector<Diagnostic> d = preds.Define("red", Source{"task.yaml", "dist_red < ", 3, 8});
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(FormatDiagnostics(Source{}, d),
            "task.yaml:3:19: error: expected an expression after '<', found end of input\n"
            "dist_red < \n"
            "           ^\n");
  d = preds.Define("blue", Source{"task.yaml", "F dist_blue < 0.05", 5, 9});
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(FormatDiagnostics(Source{}, d).find("task.yaml:5:9: error: temporal operator 'F'"),
            std::string::npos);
  d = preds.Define("near", Source{"task.yaml", "red & dist < 1", 6, 9});
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(d[0].message.find("'red' is not a comparison"), std::string::npos);
  EXPECT_TRUE(preds.Define("ok", Source{"t", "x < 1"}).empty());
  d = preds.Define("ok", Source{"t", "x < 2"});
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].message, "predicate 'ok' is defined twice");
  EXPECT_EQ(preds.names(), std::vector<std::string>{"ok"});
}

TEST(Parse, NamedQuotedAndInlinePredicates) {
  PredicateTable preds;
  ASSERT_TRUE(preds.Define("red", Source{"t", "dist_red < 0.05"}).empty());
  ParseOptions o;
  o.predicates = &preds;
  ParseResult r = Parse("F (red & F \"dist_blue < 0.05\") & F dist_green <= 0.1", o);
  ASSERT_TRUE(r.ok());
  std::vector<Formula> atoms = r.formula.Atoms();
  ASSERT_EQ(atoms.size(), 3u);
  EXPECT_EQ(atoms[0].kind(), Kind::kPredicate);
  EXPECT_EQ(atoms[0].definition().ToString(), "dist_red < 0.05");
  EXPECT_EQ(atoms[1].kind(), Kind::kCompare);
  EXPECT_EQ(atoms[1], Parse("dist_blue < 0.05", o).formula);  // quoted == unquoted
  ASSERT_EQ(r.features.size(), 3u);
  EXPECT_EQ(r.features[0].name, "dist_red");
  EXPECT_NE(r.features[0].source, nullptr);  // from the predicate's definition
  EXPECT_EQ(r.features[1].name, "dist_blue");
  EXPECT_EQ(r.features[1].location.column, 13);
  EXPECT_EQ(r.features[2].name, "dist_green");
}

TEST(Parse, ParenthesisedExpressionsAndFormulas) {
  ParseOptions o;
  o.free_atoms = true;
  EXPECT_EQ(Parse("(x + y) / 2 < 1", o).formula.kind(), Kind::kCompare);
  EXPECT_EQ(Parse("((x < 1))", o).formula.kind(), Kind::kCompare);
  EXPECT_EQ(Parse("(a) & b", o).formula.kind(), Kind::kAnd);
  EXPECT_EQ(Parse("(a) < 3", o).formula.kind(), Kind::kCompare);
  EXPECT_TRUE(Parse("T0 < 1 & U_x > 2 & Fa", o).ok());  // only single capitals are reserved
}

TEST(Parse, DeepNestingIsAnErrorNotACrash) {
  std::string deep(1000, '(');
  deep += "a";
  deep += std::string(1000, ')');
  ParseResult r = Parse(deep, ParseOptions{nullptr, true});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors[0].message.find("nested too deeply"), std::string::npos);
}

// The limit counts the levels a reader sees: 100 parentheses or operators
// parse, the 101st is refused where it opens.
TEST(Parse, NestingLimitCountsVisibleLevels) {
  auto nested = [](int n, const std::string& open, const std::string& close) {
    std::string s;
    for (int i = 0; i < n; ++i) s += open;
    s += "a";
    for (int i = 0; i < n; ++i) s += close;
    return s;
  };
  ParseOptions o{nullptr, true};
  o.free_atoms = true;
  EXPECT_TRUE(Parse(nested(100, "(", ")"), o).ok());
  EXPECT_TRUE(Parse(nested(100, "F ", ""), o).ok());
  EXPECT_TRUE(Parse(nested(99, "(a U ", ")"), o).ok());
  for (const auto& [open, close] :
       std::vector<std::pair<std::string, std::string>>{{"(", ")"}, {"!", ""}, {"F ", ""}}) {
    ParseResult r = Parse(nested(101, open, close), o);
    ASSERT_FALSE(r.ok()) << open;
    EXPECT_EQ(r.errors[0].message,
              "formula nested too deeply: more than 100 levels of parentheses and operators");
    EXPECT_EQ(r.errors[0].location.column, 1 + 100 * static_cast<int>(open.size())) << open;
  }
  std::string expr = "x";
  for (int i = 0; i < 101; ++i) expr = "(" + expr + " + 1)";
  ParseResult r = Parse(expr + " < 2", o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors[0].message.find("more than 100 levels"), std::string::npos);
}

}  // namespace
}  // namespace agrl::fsa
