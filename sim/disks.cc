#include "sim/internal/disks.h"

namespace agrl::sim {

const std::vector<std::string>& DiskNames() {
  static const std::vector<std::string> names = {"red", "green", "blue"};
  return names;
}

Eigen::Vector4f DiskColor(int i) {
  switch (i) {
    case 0: return {0.80f, 0.06f, 0.05f, 1.0f};
    case 1: return {0.05f, 0.55f, 0.10f, 1.0f};
    default: return {0.04f, 0.12f, 0.80f, 1.0f};
  }
}

namespace internal {

void PlaceDisks(std::mt19937_64& rng, const Eigen::Vector2d& xs, const Eigen::Vector2d& ys,
                double min_separation, Eigen::Vector3d* disks) {
  std::uniform_real_distribution<double> ux(xs[0], xs[1]), uy(ys[0], ys[1]);
  for (int attempt = 0;; ++attempt) {
    bool ok = true;
    for (int i = 0; i < kNumDisks && ok; ++i) {
      disks[i] = Eigen::Vector3d(ux(rng), uy(rng), 0.0);
      for (int k = 0; k < i; ++k)
        if ((disks[i] - disks[k]).norm() < min_separation) ok = false;
    }
    if (ok) return;
  }
}

std::vector<std::string> FeatureNames(int num_joints) {
  std::vector<std::string> names;
  for (int j = 0; j < num_joints; ++j) names.push_back("j" + std::to_string(j));
  for (const auto& d : DiskNames()) names.push_back("dist_" + d);
  for (const auto& d : DiskNames())
    for (const char* c : {"_x", "_y", "_z"}) names.push_back(d + c);
  for (const char* n : {"gripper_x", "gripper_y", "gripper_z", "height"}) names.push_back(n);
  return names;
}

void WriteDiskFeatures(const Eigen::Vector3d& g, const Eigen::Vector3d* disks, double* out) {
  for (int i = 0; i < kNumDisks; ++i) out[i] = (disks[i] - g).norm();
  for (int i = 0; i < kNumDisks; ++i)
    for (int c = 0; c < 3; ++c) out[kNumDisks + 3 * i + c] = disks[i][c] - g[c];
  out[12] = g.x();
  out[13] = g.y();
  out[14] = g.z();
  out[15] = g.z();  // the table top is z = 0
}

}  // namespace internal
}  // namespace agrl::sim
