// Worlds from scenes: the Bullet arm world for a robot scene, the point
// world for the point scene.

#include "app/task/worlds.h"

#include <algorithm>

#include "app/task/data_dir.h"
#include "app/task/io.h"
#include "app/task/scene_file.h"
#include "base/printable.h"
#include "sim/relabel.h"

namespace agrl::task {

std::unique_ptr<sim::World> MakeWorld(const std::string& env, int horizon) {
  sim::SceneSpec scene = env == "point"
                             ? sim::PaperScene(sim::RobotSpec::Type::kPoint)
                             : sim::PaperScene(sim::RobotSpec::Type::kUrdf,
                                               DataPath("robots/baxter_arm/baxter_arm.urdf"));
  scene.horizon = horizon;
  return WorldOf(scene);
}

std::unique_ptr<sim::World> WorldOf(const sim::SceneSpec& scene) {
  try {
    return sim::MakeWorld(scene);
  } catch (const sim::ModelError& e) {
    throw InputError(e);
  } catch (const sim::SceneError& e) {
    throw InputError(e.what());
  }
}

void WorldEnv::RecordState(double* state) const {
  w_->Observe(state);
  const Eigen::Vector3d g = w_->gripper();
  const int n = w_->observation_size();
  for (int c = 0; c < 3; ++c) state[n + c] = g[c];
}

void WorldEnv::Centres(double* centres) const {
  for (int i = 0; i < w_->num_regions(); ++i)
    for (int c = 0; c < 3; ++c) centres[3 * i + c] = w_->region(i)[c];
}

int WorldEnv::Propose(const double* states, int count, const double* centres, std::mt19937_64& rng,
                      double* out) const {
  const int n = w_->num_regions(), size = state_size(), obs = w_->observation_size();
  count = std::min(count, static_cast<int>(path_.size()));
  for (int t = 0; t < count; ++t)
    path_[static_cast<size_t>(t)] = Eigen::Map<const Eigen::Vector3d>(states + t * size + obs);
  for (int i = 0; i < n; ++i)
    from_[static_cast<size_t>(i)] = Eigen::Map<const Eigen::Vector3d>(centres + 3 * i);
  const int moved =
      sim::ProposeCentres(w_->scene(), from_.data(), path_.data(), count, rng, to_.data());
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) out[3 * i + c] = to_[static_cast<size_t>(i)][c];
  return moved;
}

void WorldEnv::Relabel(const double* state, const double* centres, double* observation,
                       double* features) const {
  const int n = w_->num_regions();
  for (int i = 0; i < n; ++i)
    to_[static_cast<size_t>(i)] = Eigen::Map<const Eigen::Vector3d>(centres + 3 * i);
  const Eigen::Vector3d g = Eigen::Map<const Eigen::Vector3d>(state + w_->observation_size());
  sim::RelabelState(*w_, state, g, to_.data(), observation, features);
}

}  // namespace agrl::task
