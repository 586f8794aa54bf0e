// Counterfactual experience (CRM), observation normalisation, correlated
// exploration noise and the product's value bound.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <set>

#include "fsa/robustness.h"
#include "learn/checkpoint.h"
#include "learn/ddpg.h"
#include "learn/mdp.h"
#include "learn/replay.h"
#include "learn/trainer.h"
#include "tests/support/learn_fixtures.h"

namespace agrl::learn {
namespace {

using test::Reach1DTwo;
using test::Task;

ProductModel Model(const fsa::Automaton& a, const ProductOptions& o) {
  ProductModel m;
  m.automaton = &a;
  m.options = o;
  m.env_obs_size = 1;
  for (const auto& s : a.states())
    if (!s.accepting && !s.trap) m.active.push_back(s.id);
  return m;
}

// One episode of a 1-D trace through a buffer: x_t, the features of red at
// 1 and green at 2 (the learn fixtures' LineEnv), the letters and atom
// robustness of each next state.
struct Trace {
  std::vector<double> xs;
  std::vector<uint64_t> letters;
  std::vector<std::vector<double>> rho;
};

Trace Read(const fsa::Automaton& a, const std::vector<double>& xs) {
  fsa::AtomEvaluator atoms(a.atoms(), {"dist_red", "dist_green"});
  Trace t;
  t.xs = xs;
  for (double x : xs) {
    double f[2] = {std::fabs(x - 1), std::fabs(x - 2)};
    std::vector<double> rho(a.atoms().size() + 1);
    uint64_t letter = 0;
    atoms.Evaluate(f, rho.data(), &letter);
    t.letters.push_back(letter);
    t.rho.push_back(rho);
  }
  return t;
}

void Fill(CounterfactualBuffer* b, const Trace& t, bool world_end) {
  const int steps = static_cast<int>(t.xs.size()) - 1;
  for (int i = 0; i < steps; ++i) {
    const float s = static_cast<float>(t.xs[i]), s2 = static_cast<float>(t.xs[i + 1]), a = 0.5f;
    const bool last = i + 1 == steps;
    b->Add(&s, &a, &s2, {t.letters[i + 1], t.rho[i + 1].data(), last && world_end}, 0, last);
  }
}

// Every stored step, taken in every non-final, non-trap q, is the product's
// transition: q' = delta(q, L(s')), r = ProductReward(q, q', rho(s')), the
// discount gamma or 0 at qf, the trap or the world's termination. n-step
// returns are the one-step transitions chained along the episode.
TEST(Counterfactual, EveryStatesTransitionIsTheProducts) {
  // Three states (q0, q1, qf); then four with a trap.
  for (const char* text : {"F (red & F green)", "!green U (red & F green)"}) {
    SCOPED_TRACE(text);
    fsa::Automaton a = fsa::Automaton::Build(Task(text));
    ProductOptions o;
    o.progress_bonus = 0.5;  // every term of the reward in play
    const ProductModel m = Model(a, o);
    const float gamma = 0.9f;
    // Through red, green, back; the world ends the episode at its last step.
    const Trace t = Read(a, {0, 0.5, 1, 1.5, 2, 2.5, 2.0, 3.0});
    const int steps = static_cast<int>(t.xs.size()) - 1;
    CounterfactualBuffer one(32, m, 1, 1, gamma, false), three(32, m, 1, 3, gamma, false);
    Fill(&one, t, true);
    Fill(&three, t, true);
    ASSERT_EQ(one.size(), steps);
    int transitions = 0;
    for (int i = 0; i < steps; ++i)
      for (int q : m.active) {
        const bool world = i + 1 == steps;
        const int next = a.Step(q, t.letters[i + 1]);
        const double r = ProductReward(a, o, q, next, t.rho[i + 1].data(), world);
        float got_r = 0, got_d = 0;
        int got_q = -1, row = -1;
        one.Transition(i, q, &got_r, &got_d, &got_q, &row);
        EXPECT_EQ(got_q, next) << i << " q" << q;
        EXPECT_EQ(row, i);
        EXPECT_FLOAT_EQ(got_r, static_cast<float>(r)) << i << " q" << q;
        EXPECT_EQ(got_d, ProductTerminal(a, next, world) ? 0.0f : gamma) << i << " q" << q;
        // Three steps: the chain of one-step transitions.
        double ret = 0, g = 1;
        int cur = q, j = i;
        for (int k = 0; k < 3; ++k) {
          float rk, dk;
          int qk, rowk;
          one.Transition(j, cur, &rk, &dk, &qk, &rowk);
          ret += g * rk;
          g *= gamma;
          cur = qk;
          if (dk == 0) {
            g = 0;
            break;
          }
          if (k == 2 || j + 1 == steps) break;  // the bootstrap row is the last one read
          ++j;
        }
        three.Transition(i, q, &got_r, &got_d, &got_q, &row);
        EXPECT_NEAR(got_r, ret, 1e-5) << i << " q" << q;
        EXPECT_NEAR(got_d, g, 1e-6) << i << " q" << q;
        EXPECT_EQ(got_q, cur);
        EXPECT_EQ(row, j);
        ++transitions;
      }
    EXPECT_EQ(transitions, steps * static_cast<int>(m.active.size()));
    // Sampling writes these transitions: s ++ onehot(q), s' ++ onehot(q').
    Batch b;
    const int nq = a.num_states();
    b.Resize(1 + nq, 1, 64);
    std::mt19937_64 rng(5);
    three.Sample(rng, 64, 0, 0.0, &b);
    std::set<int> seen_q;
    for (int c = 0; c < 64; ++c) {
      const int i = b.indices[c];
      int q = -1, q2 = -1;
      for (int k = 0; k < nq; ++k) {
        if (b.obs(1 + k, c) == 1.0f) q = k;
        if (b.next_obs(1 + k, c) == 1.0f) q2 = k;
      }
      ASSERT_GE(q, 0);
      seen_q.insert(q);
      EXPECT_EQ(b.obs(0, c), static_cast<float>(t.xs[i]));
      float r, d;
      int next, row;
      three.Transition(i, q, &r, &d, &next, &row);
      EXPECT_EQ(q2, next);
      EXPECT_EQ(b.rewards[c], r);
      EXPECT_EQ(b.discount[c], d);
      EXPECT_EQ(b.next_obs(0, c), static_cast<float>(t.xs[row + 1]));
      EXPECT_EQ(b.bc_mask[c], q == 0 ? 1.0f : 0.0f);  // the rows were taken in q0
    }
    EXPECT_EQ(seen_q.size(), m.active.size());  // every active state is drawn
  }
}

// A row holds the step, not the automaton: its bytes do not depend on the
// number of states, and a trainer with CRM stores one row per env step.
TEST(Counterfactual, MemoryPerStepDoesNotGrowWithTheAutomaton) {
  fsa::Automaton small = fsa::Automaton::Build(Task("F (red & F green)"));
  fsa::Automaton large = fsa::Automaton::Build(Task("F red & F green"));
  ASSERT_EQ(small.atoms().size(), large.atoms().size());
  ASSERT_GT(large.num_states(), small.num_states());
  ProductOptions o;
  const size_t row = CounterfactualBuffer::BytesPerRow(1, 1, 2);
  // s, s', a as float; 3 atom robustness values (2 atoms and true); the
  // letter, the row's own q, the flags.
  EXPECT_EQ(row, 3 * sizeof(float) + 3 * sizeof(double) + 8 + 4 + 1);
  for (const fsa::Automaton* a : {&small, &large}) {
    CounterfactualBuffer b(1000, Model(*a, o), 1, 1, 0.99f, false);
    const size_t bytes =
        sizeof(float) * static_cast<size_t>(b.obs.size() + b.next_obs.size() + b.actions.size()) +
        sizeof(double) * static_cast<size_t>(b.atom_rho.size()) + b.letters.size() * 8 +
        b.own_q.size() * 4 + b.flags.size();
    EXPECT_EQ(bytes, 1000 * row) << a->num_states() << " states";
  }
  // The trainer: one row per env step.
  fsa::Formula phi = Task("F (red & F green)");
  fsa::Automaton a = fsa::Automaton::Build(phi);
  Reach1DTwo env;
  auto mdp = MakeProductMdp(env, a);
  TrainConfig c = Preset("fast");
  c.crm = true;
  c.total_steps = 600;
  c.eval_every = 10000;
  c.eval_episodes = 1;
  c.warmup_steps = 300;
  Trainer trainer(*mdp, phi, c, {});
  trainer.Run({});
  TrainerSnapshot s = trainer.Snapshot();
  EXPECT_TRUE(s.crm);
  EXPECT_EQ(s.replay_size, trainer.env_steps());
  EXPECT_EQ(s.obs.rows(), 1);  // the env's observation, without the one-hot q
}

// A run with CRM, observation normalisation and Ornstein-Uhlenbeck noise,
// stopped and continued through an HDF5 checkpoint, ends bit for bit where
// the uninterrupted run does.
TEST(Counterfactual, ResumeIsBitExact) {
  fsa::Formula phi = Task("F (red & F green)");
  fsa::Automaton a = fsa::Automaton::Build(phi);
  const std::string dir = testing::TempDir();
  for (bool prioritized : {false, true}) {
    SCOPED_TRACE(prioritized ? "prioritized" : "uniform");
    TrainConfig c = Preset("fast");
    c.total_steps = 3000;
    c.eval_every = 1000;
    c.warmup_steps = 300;
    c.prioritized = prioritized;
    c.n_step = 3;
    c.crm = true;
    c.normalize_obs = true;
    c.noise_theta = 0.2;
    c.agent.critic_warmup = 0;
    test::ExpectResumeIsBitExact(
        phi, a, c, [] { return std::make_unique<Reach1DTwo>(); }, 1400, dir + "/crm.h5");
  }
  std::filesystem::remove(dir + "/crm.h5");
}

// The normaliser: Welford's mean and std of what it saw, (x - mean) / std
// clipped to +-5 on its dimensions and nothing else, frozen unless updated,
// and part of the policy in a checkpoint (a policy-only load included).
TEST(ObsNorm, StatisticsApplyAndCheckpointRoundTrip) {
  ObsNorm n(2);
  std::vector<std::array<float, 3>> xs = {{1, 10, 7}, {2, 20, 7}, {3, 30, 7}, {6, 0, 7}};
  for (const auto& x : xs) n.Update(x.data());
  EXPECT_DOUBLE_EQ(n.count(), 4);
  EXPECT_NEAR(n.mean()[0], 3.0, 1e-12);
  EXPECT_NEAR(n.mean()[1], 15.0, 1e-12);
  const double var0 = (4 + 1 + 0 + 9) / 4.0, var1 = (25 + 25 + 225 + 225) / 4.0;
  EXPECT_NEAR(n.m2()[0] / 4, var0, 1e-12);
  float out[3];
  const float in[3] = {4, 15 + 100 * static_cast<float>(std::sqrt(var1)), 7};
  n.Apply(in, out, 3);
  EXPECT_NEAR(out[0], 1 / std::sqrt(var0), 1e-6);
  EXPECT_EQ(out[1], 5.0f);  // clipped
  EXPECT_EQ(out[2], 7.0f);  // not a normalised dimension

  AgentConfig cfg;
  cfg.normalize_obs = 2;
  Agent agent(3, 1, cfg, 4);
  for (const auto& x : xs) agent.norm.Update(x.data());
  const std::string path = testing::TempDir() + "/norm.h5";
  CheckpointMeta meta;
  meta.obs_size = 3;
  meta.action_size = 1;
  SaveCheckpoint(path, agent, meta);
  for (bool policy_only : {false, true}) {
    Agent back(3, 1, AgentConfig{}, 9);  // no normaliser until the file gives one
    CheckpointMeta got;
    LoadCheckpoint(path, &back, &got, policy_only);
    EXPECT_EQ(back.norm.dims(), 2);
    EXPECT_TRUE(back.norm.mean() == agent.norm.mean());
    EXPECT_TRUE(back.norm.m2() == agent.norm.m2());
    float a1, a2;
    agent.Act(in, &a1);
    back.Act(in, &a2);
    EXPECT_EQ(a1, a2);
  }
  std::filesystem::remove(path);
}

// The critic's targets are clipped to the product's value bound: one
// positive step per state of the longest path to qf, then the success
// bonus; the loose bound when the automaton has a cycle.
TEST(ProductValueBound, LongestPathOrLoose) {
  ProductOptions o;  // rho_max 1, success bonus 20
  EXPECT_DOUBLE_EQ(ProductValueBound(fsa::Automaton::Build(Task("F red")), o), 1 + 20);
  EXPECT_DOUBLE_EQ(ProductValueBound(fsa::Automaton::Build(Task("F (red & F green)")), o), 2 + 20);
  // Either order: q0 -> {red} -> qf, two steps at most.
  EXPECT_DOUBLE_EQ(ProductValueBound(fsa::Automaton::Build(Task("F red & F green")), o), 2 + 20);
  o.progress_bonus = 2;
  EXPECT_DOUBLE_EQ(ProductValueBound(fsa::Automaton::Build(Task("F (red & F green)")), o),
                   2 * 3 + 20);
}

// Correlated noise: with theta < 1 successive exploration actions of an
// untrained (near zero) policy are correlated, with theta = 1 they are not.
TEST(Exploration, OrnsteinUhlenbeckNoiseIsCorrelated) {
  fsa::Formula phi = Task("F red");
  fsa::Automaton a = fsa::Automaton::Build(phi);
  for (double theta : {1.0, 0.1}) {
    test::Reach1D env;
    auto mdp = MakeProductMdp(env, a);
    TrainConfig c = Preset("fast");
    c.total_steps = 2000;
    c.eval_every = 100000;
    c.eval_episodes = 1;
    c.warmup_steps = 2000;  // only the noise process acts
    c.warmup_noise = 0.5;
    c.noise_theta = theta;
    Trainer trainer(*mdp, phi, c, {});
    trainer.Run({});
    TrainerSnapshot s = trainer.Snapshot();
    // Lag-1 correlation of the actions within episodes (obs row 0 is x).
    double sxy = 0, sxx = 0;
    int n = 0;
    for (int i = 0; i + 1 < s.replay_size; ++i) {
      if (s.next_obs(0, i) != s.obs(0, i + 1)) continue;  // an episode boundary
      sxy += s.actions(0, i) * s.actions(0, i + 1);
      sxx += s.actions(0, i) * s.actions(0, i);
      ++n;
    }
    ASSERT_GT(n, 1000);
    const double corr = sxy / sxx;
    if (theta == 1.0)
      EXPECT_LT(std::fabs(corr), 0.1);
    else
      EXPECT_GT(corr, 0.8);  // 1 - theta = 0.9
  }
}

}  // namespace
}  // namespace agrl::learn
