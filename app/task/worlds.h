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
class WorldEnv final : public learn::Env, public learn::RegionRelabeller {
 public:
  explicit WorldEnv(sim::World* w)
      : w_(w),
        path_(static_cast<size_t>(w->horizon()) + 1),
        from_(static_cast<size_t>(w->num_regions())),
        to_(static_cast<size_t>(w->num_regions())) {}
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
  const learn::RegionRelabeller* relabeller() const override { return this; }

  // Relabelling (sim/relabel.h): a state is the observation and the gripper.
  int state_size() const override { return w_->observation_size() + 3; }
  int centres_size() const override { return 3 * w_->num_regions(); }
  void RecordState(double* state) const override;
  void Centres(double* centres) const override;
  int Propose(const double* states, int count, const double* centres, std::mt19937_64& rng,
              double* out) const override;
  void Relabel(const double* state, const double* centres, double* observation,
               double* features) const override;

 private:
  sim::World* w_;
  // Propose's, sized for an episode at the construction: nothing is allocated in training.
  mutable std::vector<Eigen::Vector3d> path_, from_, to_;
};

}  // namespace agrl::task
