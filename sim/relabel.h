#pragma once
// Hindsight relabelling of region positions: a recorded episode replayed
// as if its target regions had been where the gripper went. The centres
// are proposed inside each region's sample box and with the scene's
// separation rule; obstacles never move. What the episode's states then
// observe and read (features) is recomputed from the recorded gripper
// positions, as the world computes it.

#include <Eigen/Core>
#include <random>

#include "sim/scene.h"
#include "sim/world.h"

namespace agrl::sim {

/// New centres for an episode whose gripper went through path[0..count):
/// the sampled target regions, in the scene's order, each moved under the
/// gripper at a step later than the region before it (the first after step
/// 0), at the region's own height: a step where that point is inside the
/// region's sample box, clear of every other region by the separation
/// rule, and where the region would hold the gripper (a step is drawn
/// uniformly among those; among the ones that fit but would not hold it
/// when there are none). Obstacles and fixed regions stay where they are.
/// A region without a fitting step stays too. Returns how many moved.
int ProposeCentres(const SceneSpec& scene, const Eigen::Vector3d* centres,
                   const Eigen::Vector3d* path, int count, std::mt19937_64& rng,
                   Eigen::Vector3d* out);

/// The observation and features of a state of `world` (its observation
/// `obs` as Observe() wrote it and its gripper position) under other region
/// centres: the robot's own block of the observation kept, every
/// <region>_rel block and every region feature recomputed. With the
/// episode's own centres, what Observe() and Features() wrote, bit for bit.
void RelabelState(const World& world, const double* obs, const Eigen::Vector3d& gripper,
                  const Eigen::Vector3d* centres, double* obs_out, double* features_out);

}  // namespace agrl::sim
