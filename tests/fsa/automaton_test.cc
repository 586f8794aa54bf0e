#include "fsa/automaton.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "fsa/export.h"
#include "fsa/parse.h"
#include "fsa/run.h"
#include "tests/support/brute_force.h"

namespace agrl::fsa {
namespace {

Automaton Build(const std::string& text) {
  ParseOptions o;
  o.free_atoms = true;
  ParseResult r = Parse(text, o);
  EXPECT_TRUE(r.ok()) << FormatDiagnostics(Source{"formula", text}, r.errors);
  return Automaton::Build(r.formula);
}

std::string G(const Automaton& a, const std::string& from, const std::string& to) {
  int f = -1, t = -1;
  for (const auto& s : a.states()) {
    if (s.name == from) f = s.id;
    if (s.name == to) t = s.id;
  }
  EXPECT_GE(f, 0) << from;
  EXPECT_GE(t, 0) << to;
  return a.GuardText(a.Guard(f, t));
}

std::string D(const Automaton& a, const std::string& name) {
  for (const auto& s : a.states())
    if (s.name == name) return a.GuardText(s.reward_guard);
  ADD_FAILURE() << name;
  return "";
}

// Paper, Example 1 and Figure 1: F a & F b over 2^{a,b}.
TEST(Automaton, PaperExample1) {
  Automaton a = Build("F a & F b");
  ASSERT_EQ(a.num_states(), 4);
  EXPECT_EQ(a.trap_state(), -1);
  EXPECT_EQ(a.states()[0].name, "q0");
  EXPECT_TRUE(a.states()[0].initial);
  EXPECT_FALSE(a.states()[0].accepting);
  EXPECT_EQ(G(a, "q0", "q0"), "!a & !b");
  EXPECT_EQ(G(a, "q0", "q1"), "a & !b");
  EXPECT_EQ(G(a, "q0", "q2"), "!a & b");
  EXPECT_EQ(G(a, "q0", "qf"), "a & b");
  EXPECT_EQ(G(a, "q1", "q1"), "!b");
  EXPECT_EQ(G(a, "q1", "qf"), "b");
  EXPECT_EQ(G(a, "q2", "q2"), "!a");
  EXPECT_EQ(G(a, "q2", "qf"), "a");
  EXPECT_EQ(G(a, "qf", "qf"), "true");
  EXPECT_EQ(D(a, "q0"), "a | b");
  EXPECT_EQ(D(a, "q1"), "b");
  EXPECT_EQ(D(a, "qf"), "false");
}

// Paper, Figure 3: task 1.
TEST(Automaton, PaperTask1) {
  Automaton a = Build("F (r & F (g & F b))");
  ASSERT_EQ(a.num_states(), 4);
  EXPECT_EQ(a.trap_state(), -1);
  EXPECT_EQ(G(a, "q0", "q1"), "r & !g");
  EXPECT_EQ(G(a, "q0", "q2"), "r & g & !b");
  EXPECT_EQ(G(a, "q0", "qf"), "r & g & b");
  EXPECT_EQ(G(a, "q0", "q0"), "!r");
  EXPECT_EQ(G(a, "q1", "q2"), "g & !b");
  EXPECT_EQ(G(a, "q1", "qf"), "g & b");
  EXPECT_EQ(G(a, "q2", "qf"), "b");
  EXPECT_EQ(D(a, "q0"), "r");
  EXPECT_EQ(D(a, "q1"), "g");
  EXPECT_EQ(D(a, "q2"), "b");
}

TEST(Automaton, Task2HasEightStates) {
  Automaton a = Build("F r & F g & F b");
  EXPECT_EQ(a.num_states(), 8);
  EXPECT_EQ(D(a, "q0"), "r | g | b");
}

TEST(Automaton, UntilHasATrap) {
  Automaton a = Build("!a U b");
  ASSERT_EQ(a.num_states(), 3);
  ASSERT_GE(a.trap_state(), 0);
  EXPECT_EQ(a.states()[a.trap_state()].name, "trap");
  EXPECT_EQ(G(a, "q0", "trap"), "a & !b");
  EXPECT_EQ(G(a, "q0", "qf"), "b");
  EXPECT_EQ(G(a, "q0", "q0"), "!a & !b");
  EXPECT_EQ(D(a, "q0"), "b");  // the trap is not a goal
  EXPECT_EQ(G(a, "trap", "trap"), "true");
}

TEST(Automaton, DegenerateFormulas) {
  Automaton t = Build("true");
  EXPECT_EQ(t.num_states(), 2);
  EXPECT_EQ(G(t, "q0", "qf"), "true");
  Automaton f = Build("false");
  EXPECT_EQ(f.num_states(), 1);
  EXPECT_EQ(f.final_state(), -1);
  EXPECT_EQ(f.trap_state(), 0);
  Automaton x = Build("X a");
  EXPECT_EQ(x.num_states(), 4);  // q0 -> q1 (any) -> qf | trap
}

TEST(Automaton, RunStepsAndFirstAccept) {
  Automaton a = Build("F (r & F (g & F b))");
  // bits: r = 1, g = 2, b = 4
  std::vector<uint64_t> letters = {0, 1, 0, 2, 2, 4, 0};
  std::vector<int> run = a.Run(letters);
  std::vector<std::string> names;
  for (int q : run) names.push_back(a.states()[q].name);
  EXPECT_EQ(names, (std::vector<std::string>{"q0", "q1", "q1", "q2", "q2", "qf", "qf"}));
  EXPECT_EQ(a.FirstAccept(letters), 5);
  EXPECT_EQ(a.FirstAccept(std::vector<uint64_t>{1, 2}), -1);
  EXPECT_EQ(a.FirstAccept(std::vector<uint64_t>{7}), 0);  // all three at once
}

// fsa::Run and RunOver over a trace of features: the letters the atoms
// give, the states Automaton::Run gives for them, the first acceptance, and
// per step the state before and after, the atoms' robustness and the
// reward of the step into it.
TEST(Automaton, RunOverATraceOfFeatures) {
  ParseOptions o;
  PredicateTable preds;
  for (const char* c : {"red", "green"})
    preds.Define(c, Source{"test", std::string("dist_") + c + " < 0.1"});
  o.predicates = &preds;
  ParseResult p = Parse("F (red & F green)", o);
  ASSERT_TRUE(p.ok());
  Automaton a = Automaton::Build(p.formula);
  // dist_red, dist_green: far, at red, between, at green, far.
  Eigen::MatrixXd f(5, 2);
  f << 0.5, 0.5, 0.05, 0.4, 0.3, 0.3, 0.4, 0.02, 0.6, 0.6;
  const Trace trace = TraceOf(f, {"dist_red", "dist_green"});
  RunResult r = fsa::Run(a, trace);
  EXPECT_EQ(r.q, a.Run(r.letters));
  EXPECT_EQ(r.steps_to_accept, 3);
  EXPECT_EQ(r.steps_to_accept, a.FirstAccept(r.letters));
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.letters[1], 1u);  // red alone
  EXPECT_EQ(r.letters[3], 2u);  // green alone
  AtomEvaluator atoms(a.atoms(), trace.names());
  int steps = 0;
  RunOver(a, atoms, trace, [&](const RunStep& s) {
    EXPECT_EQ(s.t, steps);
    EXPECT_EQ(s.from, steps == 0 ? a.initial() : r.q[static_cast<size_t>(steps - 1)]);
    EXPECT_EQ(s.to, r.q[static_cast<size_t>(steps)]);
    ASSERT_EQ(s.atom_rho.size(), a.atoms().size());
    double rho[2];
    uint64_t letter = 0;
    atoms.Evaluate(f.row(s.t).eval().data(), rho, &letter);
    EXPECT_EQ(s.letter, letter);
    EXPECT_EQ(s.atom_rho[0], rho[0]);
    EXPECT_EQ(a.Reward(s.from, s.atom_rho.data()), a.Reward(s.from, rho));
    ++steps;
  });
  EXPECT_EQ(steps, 5);
  EXPECT_FALSE(fsa::Run(a, TraceOf(f.topRows(2).eval(), {"dist_red", "dist_green"})).accepted);
}

TEST(Automaton, RewardIsRobustnessOfDq) {
  Automaton a = Build("F a & F b");
  double rho[2] = {-0.3, 0.2};
  EXPECT_DOUBLE_EQ(a.Reward(0, rho), 0.2);                 // a | b
  EXPECT_DOUBLE_EQ(a.Reward(1, rho), 0.2);                 // b
  EXPECT_DOUBLE_EQ(a.Reward(2, rho), -0.3);                // a
  EXPECT_DOUBLE_EQ(a.Reward(a.final_state(), rho), -1.0);  // false: -rho_max
  Automaton t = Build("true");
  EXPECT_DOUBLE_EQ(t.Reward(0, rho, 1.0), 1.0);  // a guard of true: finite reward
}

TEST(Automaton, ManyAtomsStillWork) {
  std::string chain = "p20";  // F (p1 & F (p2 & ... F p20)), built inside out
  for (int i = 19; i >= 1; --i) chain = "p" + std::to_string(i) + " & F (" + chain + ")";
  Automaton a = Build("F (" + chain + ")");
  EXPECT_EQ(a.num_states(), 21);
  EXPECT_TRUE(a.guards_minimal());  // all guards are single products
  std::string wide = "a0 & b0";     // 14 atoms in D_q0's support: not checked exactly
  for (int i = 1; i < 7; ++i) wide += " | a" + std::to_string(i) + " & b" + std::to_string(i);
  Automaton w = Build("F (" + wide + ")");
  EXPECT_EQ(w.num_states(), 2);
  EXPECT_FALSE(w.guards_minimal());
  EXPECT_EQ(w.GuardText(w.states()[0].reward_guard),
            "a0 & b0 | a1 & b1 | a2 & b2 | a3 & b3 | a4 & b4 | a5 & b5 | a6 & b6");
}

// Properties on random formulas: complete, guards partition 2^AP and agree
// with Step, D_q is exactly "leave for a non-trap state", and minimal: no
// two states accept the same language.
TEST(Automaton, RandomFormulasAreCompleteMinimalAndPartitioned) {
  testing::RandomWorld world;
  std::mt19937_64 rng(99);
  for (int k = 0; k < 2000; ++k) {
    Formula phi = testing::RandomFormula(rng, world, 4 + k % 2, 1 + k % 4);
    Automaton a = Automaton::Build(phi);
    const int n = a.num_states();
    const uint64_t letters = uint64_t{1} << a.atoms().size();
    ASSERT_FALSE(a.states()[0].accepting) << phi.ToString();
    for (int q = 0; q < n; ++q) {
      for (uint64_t l = 0; l < letters; ++l) {
        int hits = 0, target = -1;
        for (const AutomatonEdge& e : a.edges())
          if (e.from == q && SopContains(e.guard, l)) ++hits, target = e.to;
        ASSERT_EQ(hits, 1) << phi.ToString() << " q=" << q << " letter=" << l;
        ASSERT_EQ(target, a.Step(q, l));
        bool progress = target != q && target != a.trap_state();
        ASSERT_EQ(SopContains(a.states()[q].reward_guard, l), progress) << phi.ToString();
      }
    }
    // Minimality: every pair of states is distinguished by some word.
    std::vector<std::vector<uint8_t>> distinct(n, std::vector<uint8_t>(n, 0));
    for (int p = 0; p < n; ++p)
      for (int q = 0; q < n; ++q)
        distinct[p][q] = a.states()[p].accepting != a.states()[q].accepting;
    for (bool changed = true; changed;) {
      changed = false;
      for (int p = 0; p < n; ++p)
        for (int q = 0; q < n; ++q) {
          if (distinct[p][q]) continue;
          for (uint64_t l = 0; l < letters; ++l)
            if (distinct[a.Step(p, l)][a.Step(q, l)]) {
              distinct[p][q] = 1;
              changed = true;
              break;
            }
        }
    }
    for (int p = 0; p < n; ++p)
      for (int q = p + 1; q < n; ++q)
        ASSERT_TRUE(distinct[p][q])
            << phi.ToString() << ": " << a.states()[p].name << " ~ " << a.states()[q].name;
    // Names: q0, q1.. in id order, then qf, then trap.
    for (const auto& s : a.states()) {
      if (s.accepting) {
        EXPECT_EQ(s.name, "qf");
      } else if (s.trap && !s.initial) {
        EXPECT_EQ(s.name, "trap");
      } else {
        EXPECT_EQ(s.name, "q" + std::to_string(s.id));
      }
    }
  }
}

TEST(Export, DotMarksFinalTrapAndHighlights) {
  Automaton a = Build("!a U b");
  DotOptions o;
  o.highlight_state = 0;
  o.highlight_from = 0;
  o.highlight_to = a.final_state();
  std::string dot = ToDot(a, o);
  EXPECT_NE(dot.find("qf [label=\"qf\", shape=doublecircle]"), std::string::npos) << dot;
  EXPECT_NE(dot.find("trap [label=\"trap\", style=dashed"), std::string::npos) << dot;
  EXPECT_NE(dot.find("q0 [label=\"q0\", style=filled"), std::string::npos) << dot;
  EXPECT_NE(dot.find("q0 -> qf [label=\"b\", color="), std::string::npos) << dot;
  EXPECT_NE(dot.find("q0 -> trap [label=\"a & !b\"]"), std::string::npos) << dot;
}

TEST(Export, JsonShape) {
  Automaton a = Build("F (r & F (g & F b))");
  std::string j = ToJson(a);
  EXPECT_NE(j.find("\"formula\": \"F (r & F (g & F b))\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"atoms\": [\"r\", \"g\", \"b\"]"), std::string::npos) << j;
  EXPECT_NE(j.find("{\"id\": 0, \"name\": \"q0\", \"initial\": true, \"accepting\": false, "
                   "\"trap\": false}"),
            std::string::npos)
      << j;
  EXPECT_NE(j.find("{\"from\": 0, \"to\": 1, \"guard\": \"r & !g\"}"), std::string::npos) << j;
  EXPECT_NE(j.find("\"reward_guards\": {\"q0\": \"r\", \"q1\": \"g\", \"q2\": \"b\", \"qf\": "
                   "\"false\"}"),
            std::string::npos)
      << j;
  EXPECT_EQ(JsonNumber(-std::numeric_limits<double>::infinity()), "\"-inf\"");
  EXPECT_EQ(JsonString("a\"b\\\n"), "\"a\\\"b\\\\\\n\"");
}

}  // namespace
}  // namespace agrl::fsa
