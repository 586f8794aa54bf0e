#include "fsa/robustness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fsa/automaton.h"
#include "fsa/parse.h"
#include "tests/support/brute_force.h"

namespace agrl::fsa {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Trace OneFeature(std::vector<double> xs) {
  Eigen::MatrixXd v(static_cast<int>(xs.size()), 1);
  for (size_t i = 0; i < xs.size(); ++i) v(static_cast<int>(i), 0) = xs[i];
  return Trace({"x"}, v);
}

Formula P(const std::string& text) {
  ParseResult r = Parse(text);
  EXPECT_TRUE(r.ok()) << FormatDiagnostics(Source{"formula", text}, r.errors);
  return r.formula;
}

double Rho(const std::string& text, const Trace& tr, double rho_max = kInf) {
  RobustnessEvaluator e(P(text), tr.names(), RobustnessOptions{rho_max});
  return e.Robustness(tr);
}

TEST(Robustness, HandComputedValues) {
  Trace tr = OneFeature({3, 1, -2});
  EXPECT_EQ(Rho("x < 0", tr), -3);         // first state only
  EXPECT_EQ(Rho("F x < 0", tr), 2);        // best state: the last (closed interval)
  EXPECT_EQ(Rho("x > 0 U x < 0", tr), 1);  // k = 2: min(2, min(3, 1))
  EXPECT_EQ(Rho("X x < 2", tr), 1);
  EXPECT_EQ(Rho("X X X true", tr), -kInf);  // strong next past the end
  EXPECT_EQ(Rho("X X X true", tr, 1.0), -1.0);
  EXPECT_EQ(Rho("true", tr, 2.5), 2.5);
  EXPECT_EQ(Rho("x < 10 T x < 0", tr), 2);  // some m < k with x < 10: yes
  EXPECT_EQ(Rho("x < 0 T x < 0", tr), -1);  // the x < 0 state must come strictly first
  EXPECT_EQ(Rho("x > 2 -> F x < -1", tr), 1);
  EXPECT_EQ(Rho("norm(x, 4) - 5 < 0", tr), 0);  // sqrt(9 + 16) = 5
}

TEST(Robustness, WindowedLeftOperandOfThen) {
  // (F (a & F b)) T c: a, later b, and c after that; the left side is judged
  // on the window that ends where c starts.
  Eigen::MatrixXd v(4, 3);
  v << 1, -1, -1,  // a
      -1, 1, -1,   // b
      -1, -1, 1,   // c
      -1, -1, -1;
  Trace tr({"a", "b", "c"}, v);
  ParseResult r = Parse("(F (a > 0 & F b > 0)) T c > 0");
  ASSERT_TRUE(r.ok());
  RobustnessEvaluator e(r.formula, tr.names());
  EXPECT_TRUE(e.Satisfied(tr));
  EXPECT_EQ(e.Robustness(tr), 1);
  Eigen::MatrixXd w = v;
  w.row(1).swap(w.row(2));  // c before b: the b window does not end before c
  Trace bad({"a", "b", "c"}, w);
  EXPECT_FALSE(e.Satisfied(bad));
  EXPECT_LT(e.Robustness(bad), 0);
}

TEST(Robustness, SignalAndPrefix) {
  Trace tr = OneFeature({3, 1, -2});
  RobustnessEvaluator e(P("F x < 0"), tr.names());
  std::span<const double> s = e.Signal(tr);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0], 2);
  EXPECT_EQ(s[1], 2);
  EXPECT_EQ(s[2], 2);
  EXPECT_EQ(e.PrefixRobustness(tr), (std::vector<double>{-3, -1, 2}));
}

TEST(Robustness, FeatureChecksAreLocated) {
  ParseResult r = Parse("F dist_rde < 0.05");
  std::vector<Diagnostic> d = CheckFeatures(r.features, {"dist_red", "dist_green"});
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(FormatDiagnostics(Source{"formula", "F dist_rde < 0.05"}, d),
            "formula:1:3: error: unknown feature 'dist_rde' (available: dist_red dist_green)\n"
            "F dist_rde < 0.05\n"
            "  ^~~~~~~~\n");
}

// The differential test of the brief: >= 2000 random formulas (4 atoms,
// nesting depth >= 4, temporal left operands of U/T) x random traces of 1 to
// 12 states, against the brute-force definitions; and the automaton's
// acceptance against the Boolean semantics on every trace.
TEST(Robustness, DifferentialAgainstDefinitionsAndAutomaton) {
  testing::RandomWorld world;
  std::mt19937_64 rng(20261212);
  int formulas = 0, traces = 0, positive = 0, negative = 0;
  for (int k = 0; k < 2000; ++k) {
    Formula phi = testing::RandomFormula(rng, world, 4 + k % 2);
    ++formulas;
    Automaton a = Automaton::Build(phi);
    RobustnessEvaluator inf_eval(phi, world.features);
    RobustnessEvaluator one_eval(phi, world.features, RobustnessOptions{1.0});
    for (int t = 0; t < 4; ++t) {
      int n = 1 + static_cast<int>(rng() % 12);
      Trace tr = testing::RandomTrace(rng, world, n);
      ++traces;
      for (double rho_max : {kInf, 1.0}) {
        RobustnessEvaluator& e = rho_max == kInf ? inf_eval : one_eval;
        std::span<const double> sig = e.Signal(tr);
        std::vector<double> got(sig.begin(), sig.end());
        for (int i = 0; i < n; ++i) {
          double want = testing::BruteRobustnessWindow(phi, tr, i, n - 1, rho_max);
          if (std::isinf(want)) {
            ASSERT_EQ(got[i], want) << phi.ToString() << " i=" << i;
          } else {
            ASSERT_NEAR(got[i], want, 1e-12) << phi.ToString() << " i=" << i << " n=" << n;
          }
        }
        std::vector<double> prefix = e.PrefixRobustness(tr);
        for (int j = 0; j < n; ++j) {
          double want = testing::BruteRobustnessWindow(phi, tr, 0, j, rho_max);
          if (std::isinf(want)) {
            ASSERT_EQ(prefix[j], want) << phi.ToString();
          } else {
            ASSERT_NEAR(prefix[j], want, 1e-12) << phi.ToString() << " j=" << j;
          }
        }
      }
      bool sat = inf_eval.Satisfied(tr);
      ASSERT_EQ(sat, testing::BruteSatisfied(phi, tr)) << phi.ToString();
      double rho = inf_eval.Robustness(tr);
      if (rho > 0) {
        ASSERT_TRUE(sat) << phi.ToString() << " rho=" << rho;
      }
      if (rho < 0) {
        ASSERT_FALSE(sat) << phi.ToString() << " rho=" << rho;
      }
      positive += rho > 0;
      negative += rho < 0;
      std::vector<uint64_t> letters = testing::Letters(tr, a.atoms(), world.features);
      std::vector<int> run = a.Run(letters);
      ASSERT_EQ(run.back() == a.final_state(), sat)
          << phi.ToString() << " on a trace of " << n << " states";
      // Every prefix too: the automaton tracks satisfaction state by state.
      for (int j = 0; j < n; ++j) {
        bool prefix_sat = testing::BruteSatisfied(phi, tr.Prefix(j + 1));
        ASSERT_EQ(run[j] == a.final_state(), prefix_sat) << phi.ToString() << " prefix " << j;
      }
    }
  }
  EXPECT_EQ(formulas, 2000);
  EXPECT_EQ(traces, 8000);
  // The generator must exercise both verdicts.
  EXPECT_GT(positive, 500);
  EXPECT_GT(negative, 500);
}

}  // namespace
}  // namespace agrl::fsa
