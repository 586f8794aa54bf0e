// A point robot among a scene's regions: 3-D position, velocity actions,
// no physics; the same features as the arm world (without joints).

#include <algorithm>
#include <cmath>
#include <random>

#include "sim/world.h"

namespace agrl::sim {
namespace {

class PointWorld final : public World {
 public:
  explicit PointWorld(const SceneSpec& scene) : scene_(scene), config_(scene.robot) {
    for (const char* a : {"gripper_x", "gripper_y", "gripper_z"}) obs_names_.push_back(a);
    obs_keys_.push_back({"gripper_pos", 3});
    for (const auto& r : scene_.regions) {
      for (const char* a : {"_x", "_y", "_z"}) obs_names_.push_back(r.name + a);
      obs_keys_.push_back({r.name + "_rel", 3});
    }
    feature_names_ = SceneFeatureNames(scene_, 0);
    centres_.assign(scene_.regions.size(), Eigen::Vector3d::Zero());
    Reset(0);
  }

  std::string name() const override { return "point"; }
  const SceneSpec& scene() const override { return scene_; }
  int observation_size() const override { return static_cast<int>(obs_names_.size()); }
  int action_size() const override { return 3; }
  double action_limit() const override { return config_.max_speed; }
  const std::vector<std::string>& observation_names() const override { return obs_names_; }
  const std::vector<ObsKey>& observation_keys() const override { return obs_keys_; }
  const std::vector<std::string>& feature_names() const override { return feature_names_; }
  int step_count() const override { return step_; }
  int horizon() const override { return scene_.horizon; }
  double control_period() const override { return 1.0 / scene_.control_hz; }

  void Reset(uint64_t seed) override {
    rng_.seed(seed);
    internal::PlaceRegions(scene_, rng_, centres_.data());
    std::uniform_real_distribution<double> ux(config_.lower.x(), config_.upper.x()),
        uy(config_.lower.y(), config_.upper.y()), uz(config_.min_start_height, config_.upper.z());
    for (int attempt = 0;; ++attempt) {
      p_ = Eigen::Vector3d(ux(rng_), uy(rng_), uz(rng_));
      if (!internal::InsideObstacle(scene_, centres_.data(), p_)) break;
      if (attempt >= 100000)
        throw SceneError(scene_.source +
                         ": error: no start position of the point outside the obstacles");
    }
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
    r.terminated = config_.terminate_at_table && p_.z() < scene_.table_margin;
    r.truncated = step_ >= scene_.horizon;
    return r;
  }

  void Observe(double* obs) const override {
    for (int c = 0; c < 3; ++c) obs[c] = p_[c];
    for (size_t d = 0; d < centres_.size(); ++d)
      for (int c = 0; c < 3; ++c) obs[3 + 3 * d + c] = centres_[d][c] - p_[c];
  }
  void Features(double* f) const override {
    internal::WriteRegionFeatures(scene_, p_, centres_.data(), f);
  }
  Eigen::Vector3d gripper() const override { return p_; }
  Eigen::Vector3d region(int i) const override { return centres_[static_cast<size_t>(i)]; }

  std::vector<double> SaveState() const override {
    std::vector<double> s = {p_.x(), p_.y(), p_.z()};
    for (const auto& c : centres_)
      for (int k = 0; k < 3; ++k) s.push_back(c[k]);
    s.push_back(step_);
    return s;
  }
  void RestoreState(const std::vector<double>& s) override {
    const size_t expected = 3 + 3 * centres_.size() + 1;
    if (s.size() != expected)
      throw SceneError(scene_.source + ": error: a state of the point world has " +
                       std::to_string(expected) + " values (the point, " +
                       std::to_string(centres_.size()) + " region centres, the step), got " +
                       std::to_string(s.size()) + ": recorded in another scene?");
    p_ = Eigen::Vector3d(s[0], s[1], s[2]);
    for (size_t d = 0; d < centres_.size(); ++d)
      for (int c = 0; c < 3; ++c) centres_[d][c] = s[3 + 3 * d + c];
    step_ = static_cast<int>(s.back());
  }

  SceneState Snapshot() const override {
    SceneState s;
    s.gripper = p_;
    s.regions = centres_;
    return s;
  }

 private:
  SceneSpec scene_;
  RobotSpec config_;
  std::vector<std::string> obs_names_, feature_names_;
  std::vector<ObsKey> obs_keys_;
  std::mt19937_64 rng_;
  std::vector<Eigen::Vector3d> centres_;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
  int step_ = 0;
};

}  // namespace

std::unique_ptr<World> MakePointWorld(const SceneSpec& scene) {
  return std::make_unique<PointWorld>(scene);
}

std::unique_ptr<World> MakeWorld(const SceneSpec& scene) {
  if (scene.robot.type == RobotSpec::Type::kPoint) return MakePointWorld(scene);
  return MakeArmWorld(scene);
}

}  // namespace agrl::sim
