// agrl::task's TaskEnv and VectorTaskEnv (what the Python module wraps):
// the episode structure, misuse, and the vector's threads giving the
// results of stepping each environment alone. Runs under the sanitizers.

#include "app/task/task_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "app/task/data_dir.h"
#include "app/task/task.h"
#include "app/task/worlds.h"
#include "fsa/robustness.h"
#include "fsa/trace.h"

namespace agrl::task {
namespace {

std::string Task1() { return DataPath("tasks/task1.yaml"); }

TEST(TaskEnv, EpisodeEndsAndMisuse) {
  TaskEnvOptions o;
  o.env = "point";
  o.horizon = 5;
  TaskEnv env(Task1(), o);
  EXPECT_EQ(env.observation_size(), 12 + 4);
  EXPECT_EQ(env.horizon(), 5);
  std::vector<double> a(3, 0.0);
  EXPECT_THROW(env.Step(a.data()), EnvUsageError);
  env.Reset(3);
  for (int t = 0; t < 5; ++t) {
    TaskEnvStep s = env.Step(a.data());
    EXPECT_FALSE(s.terminated);
    EXPECT_EQ(s.truncated, t == 4);
  }
  EXPECT_TRUE(env.done());
  EXPECT_THROW(env.Step(a.data()), EnvUsageError);
  env.Reset(3);
  a[1] = std::nan("");
  EXPECT_THROW(env.Step(a.data()), EnvUsageError);
}

TEST(TaskEnv, RobustnessSoFarIsThePrefixRobustness) {
  TaskEnvOptions o;
  o.env = "point";
  TaskEnv env(Task1(), o);
  env.Reset(1);
  std::vector<std::vector<double>> rows{{env.features().begin(), env.features().end()}};
  std::vector<double> a(3, 0.2);
  for (int t = 0; t < 20; ++t) {
    env.Step(a.data());
    rows.emplace_back(env.features().begin(), env.features().end());
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                    static_cast<Eigen::Index>(env.feature_names().size()));
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t k = 0; k < rows[i].size(); ++k)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = rows[i][k];
  fsa::RobustnessEvaluator e(env.task().formula(), env.feature_names());
  EXPECT_EQ(env.robustness_so_far(), e.Robustness(fsa::Trace(env.feature_names(), m)));
}

TEST(VectorTaskEnv, ThreadsGiveTheResultsOfEachEnvAlone) {
  const int n = 4, steps = 150;  // past the horizon: every env resets itself once
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> actions(static_cast<size_t>(steps * n * 7));
  for (double& v : actions) v = u(rng);
  std::vector<uint64_t> seeds{10, 11, 12, 13};
  auto run = [&](int threads) {
    VectorTaskEnv v(Task1(), n, threads);
    const int no = v.observation_size();
    std::vector<double> obs(static_cast<size_t>(n * no)), final_obs(obs.size()), rew(n), all;
    std::vector<uint8_t> term(n), trunc(n), success(n);
    std::vector<int32_t> q(n);
    v.Reset(seeds.data(), obs.data());
    VectorTaskEnv::Batch b{obs.data(),     rew.data(), term.data(),     trunc.data(),
                           success.data(), q.data(),   final_obs.data()};
    for (int t = 0; t < steps; ++t) {
      v.Step(actions.data() + static_cast<ptrdiff_t>(t) * n * 7, b);
      all.insert(all.end(), obs.begin(), obs.end());
      all.insert(all.end(), rew.begin(), rew.end());
      for (int i = 0; i < n; ++i) all.push_back(term[i] + 2 * trunc[i] + 4 * q[i]);
    }
    return all;
  };
  const std::vector<double> one = run(1);
  EXPECT_EQ(run(2), one);
  EXPECT_EQ(run(3), one);

  // Env 2 alone, until its first episode ends.
  TaskEnv alone(Task1());
  alone.Reset(12);
  std::vector<double> obs(static_cast<size_t>(alone.observation_size()));
  const size_t row = static_cast<size_t>(n * alone.observation_size() + n + n);
  for (int t = 0; t < steps; ++t) {
    TaskEnvStep s = alone.Step(actions.data() + static_cast<ptrdiff_t>(t) * n * 7 + 2 * 7);
    EXPECT_EQ(s.reward, one[row * t + n * alone.observation_size() + 2]);
    if (s.terminated || s.truncated) break;
    alone.Observe(obs.data());
    for (int k = 0; k < alone.observation_size(); ++k)
      ASSERT_EQ(obs[k], one[row * t + 2 * alone.observation_size() + k]) << t;
  }
}

TEST(TraceView, StridedViewsEvaluateAsTheOwnedTrace) {
  std::vector<std::string> names{"x", "y"};
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, 1);
  const int n = 257;
  Eigen::MatrixXd m(n, 2);
  std::vector<double> rows(static_cast<size_t>(n) * 3);  // row-major with a spare column
  for (int t = 0; t < n; ++t)
    for (int k = 0; k < 2; ++k) rows[static_cast<size_t>(t) * 3 + k] = m(t, k) = g(rng);
  fsa::ParseResult p = fsa::Parse("F (x > 1 & F (y < -1 & x > 0)) & (x < 2 U y > 1.5)");
  ASSERT_TRUE(p.ok());
  fsa::RobustnessEvaluator e(p.formula, names);
  const double owned = e.Robustness(fsa::Trace(names, m));
  const bool sat = e.Satisfied(fsa::Trace(names, m));
  fsa::Trace view = fsa::Trace::View(names, rows.data(), n, 3, 1);
  EXPECT_EQ(e.Robustness(view), owned);
  EXPECT_EQ(e.Satisfied(view), sat);
  // Row strides 2 to 6: the constant-stride kernels and the general one.
  for (int stride = 2; stride <= 6; ++stride) {
    std::vector<double> wide(static_cast<size_t>(n) * static_cast<size_t>(stride), -7.0);
    for (int t = 0; t < n; ++t)
      for (int k = 0; k < 2; ++k) wide[static_cast<size_t>(t * stride + k)] = m(t, k);
    fsa::Trace w = fsa::Trace::View(names, wide.data(), n, stride, 1);
    EXPECT_EQ(e.Robustness(w), owned) << stride;
    EXPECT_EQ(e.Satisfied(w), sat) << stride;
  }
  EXPECT_EQ(view.at(5, 1), m(5, 1));
  fsa::Trace copy = view;  // a copied view still views the same rows
  EXPECT_EQ(e.Robustness(copy), owned);
  fsa::Trace owned_copy = fsa::Trace(names, m);
  fsa::Trace moved = std::move(owned_copy);
  EXPECT_EQ(e.Robustness(moved), owned);
  EXPECT_EQ(e.Robustness(moved.Prefix(40)),
            e.Robustness(fsa::Trace(names, Eigen::MatrixXd(m.topRows(40)))));
}

}  // namespace
}  // namespace agrl::task
