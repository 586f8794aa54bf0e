// learn: gradients against finite differences, the sum tree and PER
// sampling, the FSA-augmented MDP's rewards, the shaped reward, checkpoints.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "fsa/parse.h"
#include "learn/checkpoint.h"
#include "learn/ddpg.h"
#include "learn/mdp.h"
#include "learn/mlp.h"
#include "learn/replay.h"
#include "learn/trainer.h"
#include "tests/support/learn_fixtures.h"
#include "tests/support/run.h"

namespace agrl::learn {
namespace {

using test::Reach1D;
using test::Task;

// d(sum w . f(x))/dparams and /dx against central differences (in double
// precision the networks are float, so a 1e-2 relative tolerance).
TEST(Mlp, GradientsMatchFiniteDifferences) {
  for (Output out : {Output::kLinear, Output::kTanh}) {
    std::mt19937_64 rng(3);
    Mlp net({5, 7, 6, 3}, out, rng);
    Eigen::MatrixXf x = Eigen::MatrixXf::Random(5, 4);
    Eigen::MatrixXf w = Eigen::MatrixXf::Random(3, 4);
    auto loss = [&](Mlp& n, const Eigen::MatrixXf& in) {
      return static_cast<double>((n.Forward(in).array() * w.array()).sum());
    };
    loss(net, x);
    Eigen::VectorXf grad = Eigen::VectorXf::Zero(net.num_params());
    Eigen::MatrixXf dx;
    net.Backward(w, &grad, &dx);
    const float h = 1e-2f;
    int checked = 0;
    for (int k = 0; k < net.num_params(); k += 3) {
      float saved = net.params()[k];
      net.params()[k] = saved + h;
      double lp = loss(net, x);
      net.params()[k] = saved - h;
      double lm = loss(net, x);
      net.params()[k] = saved;
      double fd = (lp - lm) / (2 * h);
      EXPECT_NEAR(grad[k], fd, 1e-2 * std::max(1.0, std::fabs(fd))) << "param " << k;
      ++checked;
    }
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 4; ++j) {
        Eigen::MatrixXf xp = x, xm = x;
        xp(i, j) += h;
        xm(i, j) -= h;
        double fd = (loss(net, xp) - loss(net, xm)) / (2 * h);
        EXPECT_NEAR(dx(i, j), fd, 1e-2 * std::max(1.0, std::fabs(fd)));
      }
    EXPECT_GT(checked, 20);
  }
}

TEST(Mlp, PredictEqualsBatchedForward) {
  std::mt19937_64 rng(1);
  Mlp net({4, 10, 2}, Output::kTanh, rng);
  Eigen::MatrixXf x = Eigen::MatrixXf::Random(4, 3);
  Eigen::MatrixXf y = net.Forward(x);
  for (int j = 0; j < 3; ++j) {
    float out[2];
    net.Predict(x.col(j).data(), out);
    EXPECT_NEAR(out[0], y(0, j), 1e-6);
    EXPECT_NEAR(out[1], y(1, j), 1e-6);
  }
}

TEST(Replay, SumTreeTotalsAndFind) {
  SumTree t(5);
  double p[5] = {1, 0, 3, 0.5, 2.5};
  for (int i = 0; i < 5; ++i) t.Set(i, p[i]);
  EXPECT_DOUBLE_EQ(t.Total(), 7.0);
  EXPECT_EQ(t.Find(0.5), 0);
  EXPECT_EQ(t.Find(1.0), 2);  // leaf 1 has no mass
  EXPECT_EQ(t.Find(3.99), 2);
  EXPECT_EQ(t.Find(4.2), 3);
  EXPECT_EQ(t.Find(6.9), 4);
  t.Set(2, 0);
  EXPECT_DOUBLE_EQ(t.Total(), 4.0);
  EXPECT_EQ(t.Find(1.2), 3);
}

// Prioritized sampling draws slot i with probability p_i^alpha / sum: a
// chi-square test over 200,000 draws (seeded), and importance weights
// (N P(i))^-beta normalised by their maximum.
TEST(Replay, PrioritizedSamplingIsProportional) {
  ReplayBuffer rb(8, 1, 1, true, 1.0);
  float o = 0, a = 0;
  for (int i = 0; i < 8; ++i) rb.Add(&o, &a, 0, &o, 0.99f);
  Batch b;
  b.Resize(1, 1, 8);
  Eigen::VectorXf td(8);
  for (int i = 0; i < 8; ++i) {
    b.indices[i] = i;
    td[i] = static_cast<float>(i + 1) - 1e-3f;  // priorities 1..8
  }
  rb.UpdatePriorities(b.indices, td, 0, 8);
  std::mt19937_64 rng(42);
  std::vector<int> counts(8, 0);
  const int draws = 200000;
  Batch s;
  s.Resize(1, 1, 8);
  for (int k = 0; k < draws / 8; ++k) {
    rb.Sample(rng, 8, 0, 0.5, &s);
    for (int j = 0; j < 8; ++j) ++counts[s.indices[j]];
  }
  double chi2 = 0;
  for (int i = 0; i < 8; ++i) {
    double expected = draws * (i + 1) / 36.0;
    chi2 += (counts[i] - expected) * (counts[i] - expected) / expected;
  }
  EXPECT_LT(chi2, 24.3);  // p = 0.001 for 7 degrees of freedom
  rb.Sample(rng, 8, 0, 0.5, &s);
  for (int j = 0; j < 8; ++j) {
    double p = (s.indices[j] + 1) / 36.0, pmin = 1 / 36.0;
    EXPECT_NEAR(s.weights[j], std::pow(8 * p, -0.5) / std::pow(8 * pmin, -0.5), 1e-5);
  }
}

// A one-dimensional Env: the point moves along x; feature dist_red = |x - 1|.
class LineEnv : public Env {
 public:
  int observation_size() const override { return 1; }
  int action_size() const override { return 1; }
  double action_limit() const override { return 1; }
  const std::vector<std::string>& feature_names() const override { return names_; }
  int horizon() const override { return 10; }
  void Reset(uint64_t) override { x_ = 0, t_ = 0; }
  EnvStep Step(const double* a) override {
    x_ += a[0];
    return {false, ++t_ >= 10};
  }
  void Observe(double* o) const override { o[0] = x_; }
  void Features(double* f) const override {
    f[0] = std::fabs(x_ - 1);
    f[1] = std::fabs(x_ - 2);
  }
  double x_ = 0;
  int t_ = 0;
  std::vector<std::string> names_ = {"dist_red", "dist_green"};
};

TEST(ProductMdp, RewardsAndQOnHandMadeTrajectory) {
  fsa::Automaton a = fsa::Automaton::Build(Task("F (red & F green)"));
  LineEnv env;
  ProductOptions paper;  // the paper's reward: no terminal values
  paper.success_bonus = paper.failure_penalty = 0;
  auto mdp = MakeProductMdp(env, a, paper);
  mdp->Reset(0, false);
  EXPECT_EQ(mdp->q(), 0);
  std::vector<double> obs(mdp->observation_size());
  mdp->Observe(obs.data());
  EXPECT_EQ(obs.size(), 1u + a.num_states());
  EXPECT_EQ(obs[1], 1.0);  // one-hot q0
  double step = 0.5;
  Transition t = mdp->Step(&step);  // x = 0.5: reward rho(s1, D_q0 = red) = 0.1 - 0.5
  EXPECT_NEAR(t.reward, -0.4, 1e-12);
  EXPECT_EQ(mdp->q(), 0);
  t = mdp->Step(&step);  // x = 1: in red; reward 0.1 - 0 = 0.1; q -> q1
  EXPECT_NEAR(t.reward, 0.1, 1e-12);
  EXPECT_EQ(a.states()[mdp->q()].name, "q1");
  t = mdp->Step(&step);  // x = 1.5: D_q1 = green: 0.1 - 0.5
  EXPECT_NEAR(t.reward, -0.4, 1e-12);
  t = mdp->Step(&step);  // x = 2: green: success
  EXPECT_NEAR(t.reward, 0.1, 1e-12);
  EXPECT_TRUE(t.success);
  EXPECT_TRUE(t.done);
  EXPECT_TRUE(t.terminal);
  // The curriculum starts in random non-final states.
  std::map<int, int> starts;
  for (int s = 0; s < 100; ++s) {
    mdp->Reset(s, true);
    ++starts[mdp->q()];
  }
  EXPECT_EQ(starts.size(), 2u);
}

// The default options add the success bonus on reaching qf and the failure
// penalty on the trap; `absorbing` credits the discounted tail instead.
TEST(ProductMdp, TerminalValues) {
  fsa::Automaton a = fsa::Automaton::Build(Task("!green U red"));
  LineEnv env;
  ProductOptions d;
  auto mdp = MakeProductMdp(env, a, d);
  mdp->Reset(0, false);
  double one = 1.0, two = 2.0;
  Transition t = mdp->Step(&one);  // x = 1: red, success
  EXPECT_TRUE(t.success);
  EXPECT_NEAR(t.reward, 0.1 + d.success_bonus, 1e-12);
  mdp->Reset(0, false);
  t = mdp->Step(&two);  // x = 2: green before red: the trap
  EXPECT_TRUE(t.terminal);
  EXPECT_FALSE(t.success);
  EXPECT_NEAR(t.reward, 0.1 - 1.0 - d.failure_penalty, 1e-12);  // D_q0 = red: 0.1 - |2 - 1|
  ProductOptions ab;
  ab.success_bonus = ab.failure_penalty = 0;
  ab.absorbing = true;
  mdp = MakeProductMdp(env, a, ab);
  mdp->Reset(0, false);
  t = mdp->Step(&one);
  EXPECT_NEAR(t.reward, 0.1 + AbsorbingTail(1.0, 0.99), 1e-9);
  EXPECT_NEAR(AbsorbingTail(1.0, 0.99), 99.0, 1e-9);
  // The bound the critic's targets are clipped to holds for every step.
  EXPECT_GE(mdp->value_max(), 100.0 - 1e-9);
}

// Q-appended demonstrations: q_t from the automaton run over the features,
// one-hot q in both observations, normalised actions, the product's reward,
// terminal at qf, nothing after it.
TEST(ProductMdp, QAppendedDemonstration) {
  fsa::Automaton a = fsa::Automaton::Build(Task("F (red & F green)"));
  // x = 0, 0.5, 1 (red), 1.5, 2 (green), 2.5 (after the task).
  const std::vector<double> xs = {0, 0.5, 1, 1.5, 2, 2.5};
  Eigen::MatrixXd obs(6, 1), act(5, 1), feat(6, 2);
  for (int t = 0; t < 6; ++t) {
    obs(t, 0) = xs[t];
    feat(t, 0) = std::fabs(xs[t] - 1);
    feat(t, 1) = std::fabs(xs[t] - 2);
  }
  act.setConstant(0.5);
  act(0, 0) = 3.0;  // beyond the limit: clipped
  ProductOptions opt;
  std::vector<DemoTransition> d =
      QAppendedDemo(a, opt, {"dist_red", "dist_green"}, obs, act, feat, 1.0);
  ASSERT_EQ(d.size(), 4u);  // s_0 -> s_4 = qf; the step after qf is not a transition
  const int nq = a.num_states();
  auto q_of = [&](const std::vector<float>& v) {
    for (int k = 0; k < nq; ++k)
      if (v[1 + k] == 1.0f) return a.states()[k].name;
    return std::string("?");
  };
  EXPECT_EQ(q_of(d[0].obs), "q0");
  EXPECT_EQ(q_of(d[1].next_obs), "q1");  // s_2 is in red
  EXPECT_EQ(q_of(d[2].obs), "q1");
  EXPECT_EQ(q_of(d[3].next_obs), "qf");
  EXPECT_FLOAT_EQ(d[0].action[0], 1.0f);
  EXPECT_FLOAT_EQ(d[1].action[0], 0.5f);
  EXPECT_FLOAT_EQ(d[0].obs[0], 0.0f);
  EXPECT_FLOAT_EQ(d[0].next_obs[0], 0.5f);
  EXPECT_NEAR(d[0].reward, 0.1 - 0.5, 1e-6);  // rho(s_1, D_q0 = red)
  EXPECT_NEAR(d[1].reward, 0.1, 1e-6);        // s_2 in red
  EXPECT_NEAR(d[2].reward, 0.1 - 0.5, 1e-6);  // rho(s_3, D_q1 = green)
  EXPECT_NEAR(d[3].reward, 0.1 + opt.success_bonus, 1e-6);
  EXPECT_FALSE(d[2].terminal);
  EXPECT_TRUE(d[3].terminal);
}

TEST(Trainer, NStepReturns) {
  const float r[4] = {1, 2, 3, 4}, g = 0.5f;
  float ret[4], disc[4];
  int span[4];
  NStepReturns(r, 4, true, 2, g, ret, disc, span);
  EXPECT_FLOAT_EQ(ret[0], 1 + 0.5f * 2);
  EXPECT_FLOAT_EQ(disc[0], 0.25f);
  EXPECT_EQ(span[0], 2);
  EXPECT_FLOAT_EQ(ret[2], 3 + 0.5f * 4);
  EXPECT_FLOAT_EQ(disc[2], 0.0f);  // the window reaches the terminal state
  EXPECT_FLOAT_EQ(ret[3], 4);
  EXPECT_EQ(span[3], 1);
  EXPECT_FLOAT_EQ(disc[3], 0.0f);
  NStepReturns(r, 4, false, 2, g, ret, disc, span);  // truncated: bootstrap at the end
  EXPECT_FLOAT_EQ(disc[3], 0.5f);
  EXPECT_FLOAT_EQ(disc[2], 0.25f);
  NStepReturns(r, 4, false, 1, g, ret, disc, span);  // one step: the paper's TD target
  for (int t = 0; t < 4; ++t) {
    EXPECT_FLOAT_EQ(ret[t], r[t]);
    EXPECT_FLOAT_EQ(disc[t], g);
  }
}

TEST(ShapedReward, ThePapersCases) {
  std::vector<double> d = {0.2, 0.03, 0.5};  // red, green, blue distances
  const double e = 0.05;
  // r_phi1: the next region in order, -2 out of order.
  EXPECT_DOUBLE_EQ(ShapedReward(0b000, d, true, e), e - 0.2);
  EXPECT_DOUBLE_EQ(ShapedReward(0b001, d, true, e), e - 0.03);  // b = 100: green next
  EXPECT_DOUBLE_EQ(ShapedReward(0b011, d, true, e), e - 0.5);   // b = 110: blue next
  EXPECT_DOUBLE_EQ(ShapedReward(0b010, d, true, e), -2);        // green before red
  EXPECT_DOUBLE_EQ(ShapedReward(0b111, d, true, e), -2);
  // r_phi2: the best region not yet reached.
  EXPECT_DOUBLE_EQ(ShapedReward(0b000, d, false, e), e - 0.03);
  EXPECT_DOUBLE_EQ(ShapedReward(0b010, d, false, e), e - 0.2);   // b = 010: red or blue
  EXPECT_DOUBLE_EQ(ShapedReward(0b011, d, false, e), e - 0.5);   // b = 110: blue
  EXPECT_DOUBLE_EQ(ShapedReward(0b101, d, false, e), e - 0.03);  // b = 101: green
}

// The shaped MDP as the paper gives it, and shaped-plus: the same reward
// with ours' bonuses and the regions reached observed. Reach1DTwo, red
// then green, driven to each in turn.
TEST(ShapedReward, ShapedPlusAddsTheBonusesAndObservesTheSubGoals) {
  const fsa::Automaton a = fsa::Automaton::Build(Task("F (red & F green)"));
  for (bool plus : {false, true}) {
    test::Reach1DTwo env;
    ShapedOptions o;
    o.regions = {"red", "green"};
    o.ordered = true;
    o.epsilon = 0.1;
    o.gamma = 0.99;
    if (plus) {
      o.observe_progress = true;
      o.success_bonus = 20;
      o.progress_bonus = 2;
    }
    auto mdp = MakeShapedMdp(env, a, o);
    ASSERT_EQ(mdp->observation_size(), plus ? 3 : 1);
    EXPECT_NEAR(mdp->value_max(), 0.1 / (1 - 0.99) + (plus ? 20 + 2 * 2 : 0), 1e-9) << plus;
    mdp->Reset(3, false);
    std::vector<double> obs(static_cast<size_t>(mdp->observation_size()));
    unsigned b = 0;
    int regions_reached = 0;
    bool success = false;
    for (int t = 0; t < env.horizon() && !success; ++t) {
      mdp->Observe(obs.data());
      if (plus) {  // the bits as they stand before the step
        EXPECT_EQ(obs[1], (b & 1u) ? 1.0 : 0.0) << t;
        EXPECT_EQ(obs[2], (b & 2u) ? 1.0 : 0.0) << t;
      }
      const double target = (b & 1u) ? -1.0 : 1.0;
      const double action = std::clamp(target - env.x_, -0.2, 0.2);
      Transition tr = mdp->Step(&action);
      const std::vector<double> dist = {std::fabs(env.x_ - 1), std::fabs(env.x_ + 1)};
      double expected = ShapedReward(b, dist, true, 0.1);
      const unsigned before = b;
      if (dist[0] < 0.1 && b == 0) b |= 1u;
      if (dist[1] < 0.1 && b == 1) b |= 2u;
      if (plus && b != before) expected += 2;
      success = tr.success;
      if (plus && success) expected += 20;
      EXPECT_DOUBLE_EQ(tr.reward, expected) << "step " << t << (plus ? " plus" : "");
      regions_reached += b != before ? 1 : 0;
    }
    EXPECT_TRUE(success);
    EXPECT_EQ(regions_reached, 2);
  }
}

// A batch of random observations, actions and rewards (Eigen's setRandom:
// the same every run), discount 0.99, unit weights.
Batch RandomBatch(int obs_size, int action_size, int n) {
  Batch b;
  b.Resize(obs_size, action_size, n);
  b.obs.setRandom();
  b.next_obs.setRandom();
  b.actions.setRandom();
  b.rewards.setRandom();
  b.discount.setConstant(0.99f);
  b.weights.setOnes();
  return b;
}

TEST(Checkpoint, RoundTripAndErrors) {
  std::string dir = testing::TempDir();
  AgentConfig c;
  Agent a(6, 2, c, 5), b(6, 2, c, 9);
  Batch batch = RandomBatch(6, 2, 8);
  Eigen::VectorXf td;
  for (int i = 0; i < 5; ++i) a.Update(batch, 4, &td);
  CheckpointMeta m;
  m.formula = "F red";
  m.env = "point";
  m.reward = "fsa";
  m.obs_size = 6;
  m.action_size = 2;
  SaveCheckpoint(dir + "/c.h5", a, m);
  CheckpointMeta got;
  LoadCheckpoint(dir + "/c.h5", &b, &got);
  EXPECT_EQ(got.formula, "F red");
  EXPECT_EQ(b.actor.params(), a.actor.params());
  EXPECT_EQ(b.critic_opt.v, a.critic_opt.v);
  EXPECT_EQ(b.updates(), 5);
  // Continuing from the checkpoint gives the same next update, bit for bit.
  Losses la = a.Update(batch, 4, &td), lb = b.Update(batch, 4, &td);
  EXPECT_EQ(la.critic, lb.critic);
  EXPECT_EQ(a.actor.params(), b.actor.params());
  Agent small(5, 2, c, 1);
  EXPECT_THROW(LoadCheckpoint(dir + "/c.h5", &small, &got), CheckpointError);
  EXPECT_THROW(LoadCheckpoint(dir + "/none.h5", &b, &got), CheckpointError);
  std::filesystem::remove_all(dir);
}

// A seeded learning smoke test: DDPG + PER on the product MDP learns a 1-D
// reach (F red from x in [-2, 2], red at x = 1, 0.2 per step) to >= 90 %
// success from q0 within 4,000 env steps (~2 s). Deterministic: the same
// every run.
TEST(Trainer, LearnsA1DReach) {
  fsa::Formula phi = Task("F red");
  fsa::Automaton a = fsa::Automaton::Build(phi);
  Reach1D env;
  auto mdp = MakeProductMdp(env, a);
  TrainConfig c = Preset("fast");
  c.total_steps = 4000;
  c.eval_every = 2000;
  c.warmup_steps = 500;
  Trainer trainer(*mdp, phi, c, {});
  std::vector<double> success;
  std::vector<ProgressRow> rows;
  EvalResult last = trainer.Run([&](const ProgressRow& r) {
    success.push_back(r.eval.success_rate);
    rows.push_back(r);
  });
  EXPECT_EQ(success.front(), 0.0);  // the untrained policy does not reach red
  // TD3 delays every other actor update: the losses reported are the last
  // actor update's, never the 0 of a critic-only one.
  for (size_t i = 1; i < rows.size(); ++i)
    EXPECT_NE(rows[i].losses.actor, 0.0f) << rows[i].env_steps;
  EXPECT_GE(last.success_rate, 0.9);
  EXPECT_LT(last.steps_to_finish_mean, 15);  // about 1.5 m at 0.2 per step: 7.5 steps on average
  // lr_end 1: the learning rates stay where they started.
  EXPECT_EQ(trainer.agent().actor_opt.lr, c.agent.actor_lr);
  EXPECT_EQ(trainer.agent().critic_opt.lr, c.agent.critic_lr);
  EXPECT_GT(last.robustness_mean, 0.0);
}

// A run stopped at a cycle boundary and continued from its snapshot (through
// an HDF5 checkpoint) ends bit for bit where the uninterrupted run does:
// networks, Adam, generators, replay (prioritized and not), counters.
TEST(Trainer, ResumeIsBitExact) {
  fsa::Formula phi = Task("F red");
  fsa::Automaton a = fsa::Automaton::Build(phi);
  std::string dir = testing::TempDir();
  for (int k = 0; k < 3; ++k) {
    const bool prioritized = k == 1;
    TrainConfig c = Preset("fast");
    c.total_steps = 3000;
    c.eval_every = 1000;
    c.warmup_steps = 300;
    c.prioritized = prioritized;
    c.n_step = 3;
    if (k == 2) c.lr_end = 0.25;  // learning rates that decay with the env steps
    SCOPED_TRACE(k == 2 ? "decaying learning rates" : prioritized ? "prioritized" : "uniform");
    test::ExpectResumeIsBitExact(
        phi, a, c, [] { return std::make_unique<Reach1D>(); }, 1400, dir + "/resume.h5");
  }
  // A policy-only checkpoint cannot be resumed; a missing file is an error.
  Agent ag(2, 1, AgentConfig{}, 0);
  CheckpointMeta m;
  SaveCheckpoint(dir + "/policy.h5", ag, m);
  TrainerSnapshot s;
  EXPECT_THROW(LoadTrainerSnapshot(dir + "/policy.h5", &s), CheckpointError);
  EXPECT_THROW(LoadTrainerSnapshot(dir + "/none.h5", &s), CheckpointError);
}

// lr_end: the learning rates fall linearly with the env steps, to the
// fraction given at the last update.
TEST(Trainer, LearningRatesDecayToLrEnd) {
  fsa::Formula phi = Task("F red");
  fsa::Automaton a = fsa::Automaton::Build(phi);
  Reach1D env;
  auto mdp = MakeProductMdp(env, a);
  TrainConfig c = Preset("fast");
  c.total_steps = 1500;
  c.eval_every = 1500;
  c.warmup_steps = 100;
  c.lr_end = 0.25;
  Trainer t(*mdp, phi, c, {});
  t.Run({});
  EXPECT_FLOAT_EQ(t.agent().actor_opt.lr, 0.25f * c.agent.actor_lr);
  EXPECT_FLOAT_EQ(t.agent().critic_opt.lr, 0.25f * c.agent.critic_lr);
  EXPECT_FLOAT_EQ(t.agent().critic2_opt.lr, 0.25f * c.agent.critic_lr);
}

// A NaN observation (a broken env) stops training with a message instead
// of training on garbage.
class NanEnv : public Reach1D {
 public:
  void Observe(double* o) const override { o[0] = t_ > 20 ? std::nan("") : x_; }
};

TEST(Trainer, StopsOnNaN) {
  fsa::Formula phi = Task("F red");
  fsa::Automaton a = fsa::Automaton::Build(phi);
  NanEnv env;
  auto mdp = MakeProductMdp(env, a);
  TrainConfig c = Preset("fast");
  c.total_steps = 3000;
  c.warmup_steps = 100;
  Trainer t(*mdp, phi, c, {});
  try {
    t.Run({});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
  }
}

// Cloning that diverges (a NaN in the demonstrations) stops before the first
// evaluation, so no checkpoint holds NaN weights; nor does any checkpoint
// write accept them.
TEST(Trainer, NaNInCloningStopsBeforeAnyCheckpoint) {
  fsa::Formula phi = Task("F red");
  fsa::Automaton a = fsa::Automaton::Build(phi);
  Reach1D env;
  auto mdp = MakeProductMdp(env, a);
  TrainConfig c = Preset("fast");
  c.total_steps = 1000;
  c.bc_updates = 20;
  std::vector<DemoTransition> demos(8);
  for (DemoTransition& d : demos) {
    d.obs.assign(static_cast<size_t>(mdp->observation_size()), 0.5f);
    d.next_obs = d.obs;
    d.action.assign(static_cast<size_t>(mdp->action_size()), std::nanf(""));
  }
  Trainer t(*mdp, phi, c, demos);
  int evaluations = 0;
  try {
    t.Run([&](const ProgressRow&) { ++evaluations; });
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("behaviour cloning diverged"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(evaluations, 0);
  ASSERT_FALSE(t.agent().finite());
  const std::string path = testing::TempDir() + "/nan.h5";
  CheckpointMeta m;
  m.formula = "F red";
  EXPECT_THROW(SaveCheckpoint(path, t.agent(), m), CheckpointError);
  EXPECT_FALSE(std::filesystem::exists(path));
}

// The Q-filter: with a frozen critic (lr 0) the cloning loss is taken over
// exactly the demonstration columns whose own action the critic values above
// the policy's, Q(s, a_demo) > Q(s, pi(s)); without it, over all of them.
TEST(Agent, QFilterClonesOnlyWhereTheDemonstrationIsBetter) {
  const int o = 6, act = 2, n = 16, demo = 8;
  std::srand(7);  // the batch (Eigen's setRandom), whatever ran before
  AgentConfig c;
  c.critic_lr = 0;
  c.critic_warmup = 0;
  Batch batch = RandomBatch(o, act, n);
  Eigen::VectorXf td;
  for (bool filter : {false, true}) {
    c.q_filter = filter;
    Agent a(o, act, c, 3);
    const Eigen::MatrixXf pi = a.actor.Forward(batch.obs).rightCols(demo);
    Eigen::MatrixXf sa(o + act, demo);
    sa.topRows(o) = batch.obs.rightCols(demo);
    sa.bottomRows(act) = batch.actions.rightCols(demo);
    const Eigen::VectorXf q_demo = a.critic.Forward(sa).row(0).transpose();
    sa.bottomRows(act) = pi;
    const Eigen::VectorXf q_pi = a.critic.Forward(sa).row(0).transpose();
    double sum = 0;
    int kept = 0;
    for (int k = 0; k < demo; ++k) {
      if (filter && !(q_demo[k] > q_pi[k])) continue;
      sum += (pi.col(k) - batch.actions.col(n - demo + k)).squaredNorm();
      ++kept;
    }
    if (filter) {
      ASSERT_GT(kept, 0);  // the batch tests both sides of the filter
      ASSERT_LT(kept, demo);
    }
    Losses l = a.Update(batch, demo, &td);
    ASSERT_TRUE(l.actor_step);
    EXPECT_NEAR(l.bc, sum / kept, 1e-5) << "q_filter " << filter << ", " << kept << " kept";
  }
  // The filter leaves the batch's own mask alone.
  EXPECT_EQ(batch.bc_mask, Eigen::VectorXf::Ones(n));
}

}  // namespace
}  // namespace agrl::learn
