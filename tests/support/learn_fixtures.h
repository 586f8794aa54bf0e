#pragma once
// Fixtures of the learn tests: small Envs and a formula parser over their
// features.

#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fsa/automaton.h"
#include "fsa/formula.h"
#include "learn/env.h"
#include "learn/trainer.h"

namespace agrl::learn::test {

/// Parses `text` over the test envs' features: red is dist_red < 0.1,
/// green dist_green < 0.1 (a parse error fails the calling test).
fsa::Formula Task(const std::string& text);

/// A one-dimensional reach: x starts in [-2, 2] (from the reset seed) and
/// moves by the action, at most 0.2 per step; dist_red = |x - 1|; horizon 50.
class Reach1D : public Env {
 public:
  int observation_size() const override { return 1; }
  int action_size() const override { return 1; }
  double action_limit() const override { return 0.2; }
  const std::vector<std::string>& feature_names() const override { return names_; }
  int horizon() const override { return 50; }
  void Reset(uint64_t seed) override;
  EnvStep Step(const double* a) override;
  void Observe(double* o) const override { o[0] = x_; }
  void Features(double* f) const override { f[0] = std::fabs(x_ - 1); }
  double x_ = 0;
  int t_ = 0;
  std::vector<std::string> names_ = {"dist_red"};
};

/// Trains on three fresh copies of E's product: straight through, and
/// stopped at `stop_at` env steps, saved to the HDF5 checkpoint `path`,
/// loaded into a third trainer and continued; expects the two to end bit
/// for bit alike (counters, networks, evaluations, the normaliser).
void ExpectResumeIsBitExact(const fsa::Formula& phi, const fsa::Automaton& a, const TrainConfig& c,
                            const std::function<std::unique_ptr<Env>()>& make_env,
                            long long stop_at, const std::string& path);

/// Reach1D with a second region: green at x = -1 (dist_green = |x + 1|).
class Reach1DTwo : public Reach1D {
 public:
  const std::vector<std::string>& feature_names() const override { return two_; }
  void Features(double* f) const override {
    f[0] = std::fabs(x_ - 1);
    f[1] = std::fabs(x_ + 1);
  }
  std::vector<std::string> two_ = {"dist_red", "dist_green"};
};

}  // namespace agrl::learn::test
