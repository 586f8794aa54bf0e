#include "sim/relabel.h"

#include <algorithm>
#include <cmath>

namespace agrl::sim {

namespace {

// PlaceRegions' separation rule for regions i and k.
bool Apart(const SceneSpec& scene, const Eigen::Vector3d* c, int i, int k) {
  const double need = std::max(
      scene.min_separation, scene.regions[i].BoundingRadius() + scene.regions[k].BoundingRadius());
  return !((c[i] - c[k]).norm() < need);
}

bool InBox(const RegionSpec& r, const Eigen::Vector3d& p) {
  return p.x() >= r.sample_lo.x() && p.x() <= r.sample_hi.x() && p.y() >= r.sample_lo.y() &&
         p.y() <= r.sample_hi.y();
}

// Holds the gripper: the region's predicate (DefaultPredicate) true there.
bool Holds(const RegionSpec& r, const Eigen::Vector3d& rel) {
  const double d = RegionDistance(r, rel);
  return r.shape == RegionShape::kBox ? d < 0 : d < r.radius;
}

}  // namespace

int ProposeCentres(const SceneSpec& scene, const Eigen::Vector3d* centres,
                   const Eigen::Vector3d* path, int count, std::mt19937_64& rng,
                   Eigen::Vector3d* out) {
  const int n = static_cast<int>(scene.regions.size());
  for (int i = 0; i < n; ++i) out[i] = centres[i];
  int moved = 0, after = 0;  // each region's step after the one before it
  for (int i = 0; i < n; ++i) {
    const RegionSpec& r = scene.regions[i];
    if (r.role != RegionRole::kTarget || !r.sampled) continue;
    // Two passes over the later steps: count the fitting ones (holding the
    // gripper, and not), then draw one; nothing is allocated.
    auto fits = [&](int t, Eigen::Vector3d* at) {
      *at = Eigen::Vector3d(path[t].x(), path[t].y(), centres[i].z());
      if (!InBox(r, *at)) return false;
      const Eigen::Vector3d keep = out[i];
      out[i] = *at;
      bool clear = true;
      for (int k = 0; k < n && clear; ++k)
        if (k != i) clear = Apart(scene, out, i, k);
      out[i] = keep;
      return clear;
    };
    int holding = 0, fitting = 0;
    Eigen::Vector3d at;
    for (int t = after + 1; t < count; ++t)
      if (fits(t, &at)) {
        ++fitting;
        if (Holds(r, at - path[t])) ++holding;
      }
    if (fitting == 0) continue;
    const bool need_hold = holding > 0;
    int pick = std::uniform_int_distribution<int>(0, (need_hold ? holding : fitting) - 1)(rng);
    for (int t = after + 1; t < count; ++t) {
      if (!fits(t, &at) || (need_hold && !Holds(r, at - path[t]))) continue;
      if (pick-- == 0) {
        out[i] = at;
        after = t;
        ++moved;
        break;
      }
    }
  }
  return moved;
}

void RelabelState(const World& world, const double* obs, const Eigen::Vector3d& g,
                  const Eigen::Vector3d* centres, double* obs_out, double* features_out) {
  const SceneSpec& scene = world.scene();
  const int n = static_cast<int>(scene.regions.size());
  // The observation: the robot's own block, then each region's centre
  // minus the gripper (World::observation_keys()); the features: the
  // robot's joints (the same values as the observation's first block on
  // the arm, none on the point world), then the region features.
  const int own = world.observation_size() - 3 * n;
  for (int k = 0; k < own; ++k) obs_out[k] = obs[k];
  for (int d = 0; d < n; ++d)
    for (int c = 0; c < 3; ++c) obs_out[own + 3 * d + c] = centres[d][c] - g[c];
  const int joints = static_cast<int>(world.feature_names().size()) - (4 * n + 4);
  for (int k = 0; k < joints; ++k) features_out[k] = obs[k];
  internal::WriteRegionFeatures(scene, g, centres, features_out + joints);
}

}  // namespace agrl::sim
