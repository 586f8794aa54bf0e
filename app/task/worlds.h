#pragma once
// Worlds from scenes, and a world as learn's Env.

#include <memory>
#include <string>
#include <vector>

#include "learn/env.h"
#include "sim/scene.h"
#include "sim/world.h"

namespace agrl::task {

/// The paper's scene with the arm ("arm") or the point robot ("point");
/// InputError when the arm's URDF cannot be loaded.
std::unique_ptr<sim::World> MakeWorld(const std::string& env, int horizon);
/// The world of a scene; InputError naming the scene when it cannot be built.
std::unique_ptr<sim::World> WorldOf(const sim::SceneSpec& scene);
/// learn::Env over a sim world (which it does not own).
class WorldEnv final : public learn::Env {
 public:
  explicit WorldEnv(sim::World* w) : w_(w) {}
  int observation_size() const override { return w_->observation_size(); }
  int action_size() const override { return w_->action_size(); }
  double action_limit() const override { return w_->action_limit(); }
  const std::vector<std::string>& feature_names() const override { return w_->feature_names(); }
  int horizon() const override { return w_->horizon(); }
  void Reset(uint64_t seed) override { w_->Reset(seed); }
  learn::EnvStep Step(const double* a) override {
    sim::StepResult r = w_->Step(a);
    return {r.terminated, r.truncated};
  }
  void Observe(double* o) const override { w_->Observe(o); }
  void Features(double* f) const override { w_->Features(f); }

 private:
  sim::World* w_;
};

}  // namespace agrl::task
