// A point robot among the three disks: 3-D position, velocity actions, no
// physics; the same features as the arm world (without joints).

#include <algorithm>
#include <cmath>
#include <random>

#include "fsa/internal/check.h"
#include "sim/internal/disks.h"
#include "sim/world.h"

namespace agrl::sim {
namespace {

class PointWorld final : public World {
 public:
  explicit PointWorld(const PointWorldConfig& c) : config_(c) {
    for (const char* a : {"gripper_x", "gripper_y", "gripper_z"}) obs_names_.push_back(a);
    for (const auto& d : DiskNames())
      for (const char* a : {"_x", "_y", "_z"}) obs_names_.push_back(d + a);
    feature_names_ = internal::FeatureNames(0);
    Reset(0);
  }

  std::string name() const override { return "point"; }
  int observation_size() const override { return 12; }
  int action_size() const override { return 3; }
  double action_limit() const override { return config_.max_speed; }
  const std::vector<std::string>& observation_names() const override { return obs_names_; }
  const std::vector<std::string>& feature_names() const override { return feature_names_; }
  int step_count() const override { return step_; }
  int horizon() const override { return config_.horizon; }
  double control_period() const override { return 1.0 / config_.control_hz; }

  void Reset(uint64_t seed) override {
    rng_.seed(seed);
    internal::PlaceDisks(rng_, config_.disk_x, config_.disk_y, config_.min_disk_separation, disks_);
    std::uniform_real_distribution<double> ux(config_.lower.x(), config_.upper.x()),
        uy(config_.lower.y(), config_.upper.y()), uz(0.12, config_.upper.z());
    p_ = Eigen::Vector3d(ux(rng_), uy(rng_), uz(rng_));
    step_ = 0;
  }

  StepResult Step(const double* action) override {
    double dt = control_period();
    for (int c = 0; c < 3; ++c) {
      double a = std::isfinite(action[c]) ? action[c] : 0.0;
      double v = std::clamp(a, -config_.max_speed, config_.max_speed);
      p_[c] = std::clamp(p_[c] + v * dt, config_.lower[c], config_.upper[c]);
    }
    ++step_;
    StepResult r;
    r.terminated = config_.terminate_at_table && p_.z() < config_.table_margin;
    r.truncated = step_ >= config_.horizon;
    return r;
  }

  void Observe(double* obs) const override {
    for (int c = 0; c < 3; ++c) obs[c] = p_[c];
    for (int d = 0; d < kNumDisks; ++d)
      for (int c = 0; c < 3; ++c) obs[3 + 3 * d + c] = disks_[d][c] - p_[c];
  }
  void Features(double* f) const override { internal::WriteDiskFeatures(p_, disks_, f); }
  Eigen::Vector3d gripper() const override { return p_; }
  Eigen::Vector3d disk(int i) const override { return disks_[i]; }

  std::vector<double> SaveState() const override {
    std::vector<double> s = {p_.x(), p_.y(), p_.z()};
    for (int d = 0; d < kNumDisks; ++d)
      for (int c = 0; c < 3; ++c) s.push_back(disks_[d][c]);
    s.push_back(step_);
    return s;
  }
  void RestoreState(const std::vector<double>& s) override {
    AGRL_CHECK(s.size() == 13, "point state has 13 values");
    p_ = Eigen::Vector3d(s[0], s[1], s[2]);
    for (int d = 0; d < kNumDisks; ++d)
      for (int c = 0; c < 3; ++c) disks_[d][c] = s[3 + 3 * d + c];
    step_ = static_cast<int>(s[12]);
  }

  SceneState Scene() const override {
    SceneState s;
    s.gripper = p_;
    for (int d = 0; d < kNumDisks; ++d) s.disks[d] = disks_[d];
    s.disk_radius = config_.disk_radius;
    return s;
  }

 private:
  PointWorldConfig config_;
  std::vector<std::string> obs_names_, feature_names_;
  std::mt19937_64 rng_;
  Eigen::Vector3d disks_[kNumDisks];
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
  int step_ = 0;
};

}  // namespace

std::unique_ptr<World> MakePointWorld(const PointWorldConfig& config) {
  return std::make_unique<PointWorld>(config);
}

}  // namespace agrl::sim
