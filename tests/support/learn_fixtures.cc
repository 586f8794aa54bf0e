#include "tests/support/learn_fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "fsa/parse.h"
#include "learn/checkpoint.h"

namespace agrl::learn::test {

fsa::Formula Task(const std::string& text) {
  static fsa::PredicateTable* preds = [] {
    auto* t = new fsa::PredicateTable;
    t->Define("red", fsa::Source{"t", "dist_red < 0.1"});
    t->Define("green", fsa::Source{"t", "dist_green < 0.1"});
    return t;
  }();
  fsa::ParseOptions o;
  o.predicates = preds;
  fsa::Formula phi = fsa::Parse(text, o).formula;
  EXPECT_FALSE(phi.is_null()) << text;
  return phi;
}

void Reach1D::Reset(uint64_t seed) {
  std::mt19937_64 r(seed);
  x_ = std::uniform_real_distribution<double>(-2, 2)(r);
  t_ = 0;
}

EnvStep Reach1D::Step(const double* a) {
  x_ += std::clamp(a[0], -0.2, 0.2);
  return {false, ++t_ >= 50};
}

void ExpectResumeIsBitExact(const fsa::Formula& phi, const fsa::Automaton& a, const TrainConfig& c,
                            const std::function<std::unique_ptr<Env>()>& make_env,
                            long long stop_at, const std::string& path) {
  std::unique_ptr<Env> e1 = make_env(), e2 = make_env(), e3 = make_env();
  auto m1 = MakeProductMdp(*e1, a), m2 = MakeProductMdp(*e2, a), m3 = MakeProductMdp(*e3, a);
  Trainer straight(*m1, phi, c, {});
  std::vector<double> rho1, rho2;
  straight.Run([&](const ProgressRow& r) { rho1.push_back(r.eval.robustness_mean); });
  Trainer first(*m2, phi, c, {});
  first.Run([&](const ProgressRow& r) { rho2.push_back(r.eval.robustness_mean); },
            [&] { return first.env_steps() >= stop_at; });
  ASSERT_LT(first.env_steps(), c.total_steps);
  CheckpointMeta meta;
  meta.formula = phi.ToString();
  meta.obs_size = m2->observation_size();
  meta.action_size = m2->action_size();
  TrainerSnapshot snap = first.Snapshot();
  SaveCheckpoint(path, first.agent(), meta, &snap);
  Trainer second(*m3, phi, c, {});
  TrainerSnapshot loaded;
  CheckpointMeta got;
  LoadCheckpoint(path, &second.agent(), &got);
  LoadTrainerSnapshot(path, &loaded);
  EXPECT_EQ(loaded.crm, c.crm);
  second.Restore(loaded);
  second.Run([&](const ProgressRow& r) { rho2.push_back(r.eval.robustness_mean); });
  EXPECT_EQ(second.env_steps(), straight.env_steps());
  EXPECT_EQ(second.agent().updates(), straight.agent().updates());
  EXPECT_TRUE(second.agent().actor.params() == straight.agent().actor.params());
  EXPECT_TRUE(second.agent().critic2.params() == straight.agent().critic2.params());
  EXPECT_TRUE(second.agent().norm.mean() == straight.agent().norm.mean());
  EXPECT_EQ(rho1, rho2);
}

}  // namespace agrl::learn::test
