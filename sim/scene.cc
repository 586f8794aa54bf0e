#include "sim/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace agrl::sim {

double RegionSpec::BoundingRadius() const {
  return shape == RegionShape::kBox ? 0.5 * size.norm() : radius;
}

int SceneSpec::FindRegion(const std::string& name) const {
  for (size_t i = 0; i < regions.size(); ++i)
    if (regions[i].name == name) return static_cast<int>(i);
  return -1;
}

SceneSpec PaperScene(RobotSpec::Type robot, const std::string& urdf) {
  SceneSpec s;
  s.robot.type = robot;
  s.robot.urdf = urdf;
  if (robot == RobotSpec::Type::kUrdf) {
    s.robot.tip = "gripper_tip";
    s.robot.joints = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
    s.robot.home = {0.252, -1.372, -0.055, 1.522,
                    0.011, 1.421,  0.0};  // gripper down over the table
    s.robot.start_spread = 0.45;
  }
  const char* names[] = {"red", "green", "blue"};
  const Eigen::Vector3f colors[] = {
      {0.80f, 0.06f, 0.05f}, {0.05f, 0.55f, 0.10f}, {0.04f, 0.12f, 0.80f}};
  for (int i = 0; i < 3; ++i) {
    RegionSpec r;
    r.name = names[i];
    r.color = colors[i];
    r.sampled = true;
    r.sample_lo = Eigen::Vector3d(0.50, -0.15, 0.0);
    r.sample_hi = Eigen::Vector3d(0.85, 0.40, 0.0);
    s.regions.push_back(r);
  }
  return s;
}

double RegionDistance(const RegionSpec& r, const Eigen::Vector3d& rel) {
  if (r.shape != RegionShape::kBox) return rel.norm();
  // Signed distance to an axis-aligned box (negative inside).
  Eigen::Vector3d q = rel.cwiseAbs() - 0.5 * r.size;
  double outside = q.cwiseMax(0.0).norm();
  double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

std::string DefaultPredicate(const RegionSpec& r) {
  if (r.shape == RegionShape::kBox) return "dist_" + r.name + " < 0";
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", r.radius);
  // The shortest text that reads back as the same double.
  for (int p = 1; p <= 17; ++p) {
    char c[64];
    std::snprintf(c, sizeof c, "%.*g", p, r.radius);
    if (std::strtod(c, nullptr) == r.radius) {
      std::snprintf(b, sizeof b, "%s", c);
      break;
    }
  }
  return "dist_" + r.name + " < " + b;
}

std::vector<std::string> SceneFeatureNames(const SceneSpec& scene, int num_joints) {
  std::vector<std::string> names;
  for (int j = 0; j < num_joints; ++j) names.push_back("j" + std::to_string(j));
  for (const auto& r : scene.regions) names.push_back("dist_" + r.name);
  for (const auto& r : scene.regions)
    for (const char* c : {"_x", "_y", "_z"}) names.push_back(r.name + c);
  for (const char* n : {"gripper_x", "gripper_y", "gripper_z", "height"}) names.push_back(n);
  return names;
}

namespace internal {

void PlaceRegions(const SceneSpec& scene, std::mt19937_64& rng, Eigen::Vector3d* centres,
                  const Reach* reach) {
  const int n = static_cast<int>(scene.regions.size());
  auto apart = [&](int i, int k) {
    double need = std::max(scene.min_separation,
                           scene.regions[i].BoundingRadius() + scene.regions[k].BoundingRadius());
    return !((centres[i] - centres[k]).norm() < need);
  };
  auto reachable = [&](int i) {
    return reach == nullptr || (centres[i] - reach->centre).norm() <= reach->radius;
  };
  for (int i = 0; i < n; ++i)
    if (!scene.regions[i].sampled) centres[i] = scene.regions[i].at;
  std::vector<long> out_of_reach;  // filled on the first rejection: a reset allocates nothing
  const long kAttempts = 100000;
  for (long attempt = 0;; ++attempt) {
    if (attempt >= kAttempts) {
      for (int i = 0; i < n && !out_of_reach.empty(); ++i)
        if (out_of_reach[static_cast<size_t>(i)] > kAttempts / 2) {
          char b[64];
          std::snprintf(b, sizeof b, "%.3g m", reach->radius);
          throw SceneError(scene.source + ": error: region '" + scene.regions[i].name +
                           "': " + std::to_string(out_of_reach[static_cast<size_t>(i)]) + " of " +
                           std::to_string(kAttempts) + " samples were beyond the robot's reach (" +
                           b + " from joint " + reach->joint + "): move its sample box closer");
        }
      throw SceneError(
          scene.source + ": error: cannot place the regions " +
          std::to_string(scene.min_separation) +
          " m apart without overlap in 100000 attempts: widen their sample boxes or lower "
          "min_separation");
    }
    bool ok = true;
    for (int i = 0; i < n && ok; ++i) {
      const RegionSpec& r = scene.regions[i];
      if (r.sampled) {
        std::uniform_real_distribution<double> ux(r.sample_lo.x(), r.sample_hi.x()),
            uy(r.sample_lo.y(), r.sample_hi.y());
        // Two draws in this order (the paper's disks, bit for bit), a third
        // only when the box has a height.
        centres[i] = Eigen::Vector3d(ux(rng), uy(rng), 0.0);
        if (r.sample_hi.z() > r.sample_lo.z()) {
          std::uniform_real_distribution<double> uz(r.sample_lo.z(), r.sample_hi.z());
          centres[i].z() = uz(rng);
        } else {
          centres[i].z() = r.sample_lo.z();
        }
        if (!reachable(i)) {
          if (out_of_reach.empty()) out_of_reach.assign(static_cast<size_t>(n), 0);
          ++out_of_reach[static_cast<size_t>(i)];
          ok = false;
        }
      }
      for (int k = 0; k < i && ok; ++k)
        if (r.sampled || scene.regions[k].sampled) ok = apart(i, k);
    }
    if (ok) return;
  }
}

void WriteRegionFeatures(const SceneSpec& scene, const Eigen::Vector3d& g,
                         const Eigen::Vector3d* centres, double* out) {
  const int n = static_cast<int>(scene.regions.size());
  for (int i = 0; i < n; ++i) out[i] = RegionDistance(scene.regions[i], centres[i] - g);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) out[n + 3 * i + c] = centres[i][c] - g[c];
  out[4 * n] = g.x();
  out[4 * n + 1] = g.y();
  out[4 * n + 2] = g.z();
  out[4 * n + 3] = g.z();  // the table top is z = 0
}

bool InsideObstacle(const SceneSpec& scene, const Eigen::Vector3d* centres,
                    const Eigen::Vector3d& p) {
  for (size_t i = 0; i < scene.regions.size(); ++i)
    if (scene.regions[i].role == RegionRole::kObstacle &&
        RegionDistance(scene.regions[i], centres[i] - p) <
            (scene.regions[i].shape == RegionShape::kBox ? 0.0 : scene.regions[i].radius))
      return true;
  return false;
}

}  // namespace internal
}  // namespace agrl::sim
