#pragma once
// Shared by the arm and point worlds: disk placement and the feature layout.

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "sim/world.h"

namespace agrl::sim::internal {

/// Non-overlapping disk centres on the table (z = 0) inside the box.
void PlaceDisks(std::mt19937_64& rng, const Eigen::Vector2d& xs, const Eigen::Vector2d& ys,
                double min_separation, Eigen::Vector3d* disks);

/// Feature names: [joint names j0..j{n-1}], dist_red, dist_green, dist_blue,
/// red_x, red_y, red_z, green_*, blue_* (disk minus gripper), gripper_x,
/// gripper_y, gripper_z, height.
std::vector<std::string> FeatureNames(int num_joints);

/// Writes the features after the joints (the same layout for every world).
void WriteDiskFeatures(const Eigen::Vector3d& gripper, const Eigen::Vector3d* disks,
                       double* out);

}  // namespace agrl::sim::internal
