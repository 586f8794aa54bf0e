#pragma once
// A scripted demonstrator standing in for the paper's human demonstrations:
// a Cartesian controller that visits disks one after another with
// minimum-jerk profiles, speed variation and noise; on the arm it maps
// Cartesian velocities to joint velocities by damped least squares on the
// Jacobian of the gripper (and of a point above it, to keep it pointing down).
// Which disk comes next is the task's business: a RegionChooser decides.

#include <Eigen/Core>
#include <functional>
#include <random>
#include <vector>

#include "sim/world.h"

namespace agrl::sim {

/// Decides, from the features of the current state, which disk to visit
/// next (0 red, 1 green, 2 blue), or -1 when the task is done. Called once
/// per control step after the state is reached; may keep its own state.
class RegionChooser {
 public:
  virtual ~RegionChooser() = default;
  /// A new episode whose first state has these features.
  virtual void Reset(const double* features) = 0;
  /// The state just reached.
  virtual void Observe(const double* features) = 0;
  /// The region to head for now, or -1 when the task is done.
  virtual int Choose(std::mt19937_64& rng) = 0;
  /// The regions to stay out of on the way to the last choice (obstacles,
  /// and regions the task forbids there); none by default.
  virtual void Avoid(std::vector<int>* regions) const { regions->clear(); }
};

struct DemonstratorConfig {
  double mean_duration = 12.0;    ///< s: the paper's demonstrations are about 12 s long
  double speed_variation = 0.25;  ///< durations scaled by U[1 - v, 1 + v]
  double hover = 0.022;           ///< m above a disk's centre when visiting it
  double travel_height = 0.12;    ///< m: lift between disks
  double dwell = 0.5;             ///< s at each disk
  double gain = 4.0;              ///< 1/s: position feedback
  double noise = 0.01;            ///< m/s: smooth velocity noise (OU process)
  double damping = 0.05;          ///< DLS lambda
  int max_steps = 600;            ///< give up after this many control steps
  /// Time-free state feedback instead of timed minimum-jerk plans: the
  /// Cartesian velocity is a function of the current state and target only
  /// (head for the disk at `cruise_speed` times the demo's speed factor,
  /// slowing within cruise / feedback_gain of it, lifted while far from it
  /// horizontally; no dwell). A policy can clone these (a minimum-jerk demo
  /// starts each leg at rest, so its first action from rest is ~0: a fixed
  /// point for behaviour cloning). The paper's human demonstrations were
  /// timed; training uses this style and says so.
  bool feedback = false;
  double cruise_speed = 0.5;   ///< m/s (feedback)
  double feedback_gain = 8.0;  ///< 1/s (feedback)
  double min_speed = 0.0;      ///< m/s (feedback): the slowest approach, times the speed factor
  double clearance =
      0.04;  ///< m: passing over a region to avoid, this far above its top and beside it
};

/// What stopped a demonstration that did not finish.
enum class DemoStop {
  kNone,         ///< it finished (the chooser said done)
  kTimeout,      ///< max_steps ran out with nothing else in the way
  kJointLimit,   ///< it ended with a joint at one of its limits
  kTable,        ///< the tip came down to the table (the episode's end)
  kObstacle,     ///< it ended held up beside a region it must pass over
  kSingularity,  ///< it ended where the tip cannot move in some direction
};
const char* DemoStopName(DemoStop stop);

/// One recorded demonstration: states s_0..s_N and actions a_0..a_{N-1}.
struct Trajectory {
  Eigen::MatrixXd observations;  ///< (N + 1) x observation_size
  Eigen::MatrixXd actions;       ///< N x action_size
  Eigen::MatrixXd states;        ///< (N + 1) x state size (World::SaveState)
  Eigen::MatrixXd features;      ///< (N + 1) x features
  bool finished = false;         ///< the chooser said done before max_steps
  DemoStop stop = DemoStop::kNone;
  int target = -1;       ///< the region it was heading for at its end (-1: none)
  double closest = 0;    ///< m: the tip's closest approach to that region's surface
  int limit_joint = -1;  ///< kJointLimit: the action component (joint) at its limit
  int length() const { return static_cast<int>(actions.rows()); }
};

/// Runs the demonstrator from world.Reset(seed). The world's horizon does
/// not stop it (only max_steps and the chooser do); a table termination does.
Trajectory Demonstrate(World& world, uint64_t seed, RegionChooser& chooser,
                       const DemonstratorConfig& config = {});

/// Replays recorded joint angles (or point positions) kinematically: sets
/// each recorded state and calls `visit` with the world in it.
void ReplayStates(World& world, const Eigen::MatrixXd& states,
                  const std::function<void(int step, const World& w)>& visit);

}  // namespace agrl::sim
