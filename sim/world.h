#pragma once
// The worlds a task runs in: the paper's arm on a table with three coloured
// disks (Bullet), and a point robot among the same disks (no physics). Each
// world owns its RNG, seeded at every Reset; same seed, same trajectory, bit
// for bit. Frames: world, z up, the table top at z = 0; metres, radians.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/model.h"

namespace agrl::sim {

inline constexpr int kNumDisks = 3;
/// "red", "green", "blue".
const std::vector<std::string>& DiskNames();
/// Linear RGB colour of disk i.
Eigen::Vector4f DiskColor(int i);

/// Why an episode ended.
struct StepResult {
  bool terminated = false;  ///< the gripper came too close to the table
  bool truncated = false;   ///< the horizon was reached
  bool done() const { return terminated || truncated; }
};

/// Everything a renderer needs of one instant, as plain values.
struct SceneState {
  std::vector<Eigen::Isometry3d> link_poses;  ///< per model link (empty for the point world)
  Eigen::Vector3d gripper = Eigen::Vector3d::Zero();
  Eigen::Vector3d disks[kNumDisks];
  double disk_radius = 0.05;
};

class World {
 public:
  virtual ~World() = default;

  virtual std::string name() const = 0;  ///< "arm" or "point"
  virtual int observation_size() const = 0;
  virtual int action_size() const = 0;
  /// Per-component action bound: actions are clipped to [-limit, limit].
  virtual double action_limit() const = 0;
  /// Names of the observation components, in order.
  virtual const std::vector<std::string>& observation_names() const = 0;
  /// Names of the features predicates may use (dist_red, red_x, ..., height).
  virtual const std::vector<std::string>& feature_names() const = 0;

  /// A new episode: random disks and robot configuration from `seed`.
  virtual void Reset(uint64_t seed) = 0;
  /// Applies one action (size action_size()) for one control period.
  virtual StepResult Step(const double* action) = 0;
  virtual int step_count() const = 0;
  virtual int horizon() const = 0;

  virtual void Observe(double* observation) const = 0;  ///< size observation_size()
  virtual void Features(double* features) const = 0;    ///< size feature_names().size()

  /// The gripper (end effector) position in the world frame.
  virtual Eigen::Vector3d gripper() const = 0;
  virtual Eigen::Vector3d disk(int i) const = 0;

  /// The full state (robot, disks, step counter) and its restoration.
  virtual std::vector<double> SaveState() const = 0;
  virtual void RestoreState(const std::vector<double>& state) = 0;

  virtual SceneState Scene() const = 0;
  /// The robot model (nullptr for the point world) and its gripper link.
  virtual const RobotModel* model() const { return nullptr; }
  virtual int tip_link() const { return -1; }
  /// The physics engine's own link poses (link -> world), to check the
  /// model's kinematics against; empty for the point world.
  virtual std::vector<Eigen::Isometry3d> PhysicsLinkPoses() const { return {}; }

  /// Seconds per control step.
  virtual double control_period() const = 0;
};

/// The arm world's parameters, with the paper's defaults.
struct ArmWorldConfig {
  std::string urdf = "assets/robots/baxter_arm/baxter_arm.urdf";
  std::string tip_link = "gripper_tip";
  double control_hz = 20;
  double physics_hz = 240;
  int horizon = 100;
  double max_joint_velocity = 1.0;  ///< rad/s: the action clip
  /// Reset when the gripper is lower than this above the table (m). The
  /// disks lie on the table and the predicates ask for 5 cm: 1 cm leaves
  /// them reachable.
  double table_margin = 0.01;
  double disk_radius = 0.05;
  double min_disk_separation = 0.14;  ///< between disk centres (m)
  Eigen::Vector2d disk_x{0.50, 0.85};  ///< sampling box on the table (m)
  Eigen::Vector2d disk_y{-0.15, 0.40};
  /// Initial joints: home +- spread (rad), inside the limits, gripper above
  /// the table by at least min_start_height.
  double start_spread = 0.45;
  double min_start_height = 0.12;
  int solver_iterations = 4;  // measured: worst velocity error 2.5 % (10 iterations: 1.1 %, 13 % slower)
  double motor_max_impulse = 50;  ///< per joint, per physics step (N m s)
};

struct PointWorldConfig {
  double control_hz = 20;
  int horizon = 100;
  double max_speed = 0.5;  ///< m/s per axis: the action clip
  /// The point rests on the table (z >= 0) instead of ending the episode
  /// there, unless this is set: the arm world's rule, off for quick experiments.
  bool terminate_at_table = false;
  double table_margin = 0.01;
  double disk_radius = 0.05;
  double min_disk_separation = 0.14;
  Eigen::Vector2d disk_x{0.50, 0.85};
  Eigen::Vector2d disk_y{-0.15, 0.40};
  Eigen::Vector3d lower{0.3, -0.35, 0.0};  ///< the box the point stays in
  Eigen::Vector3d upper{1.05, 0.6, 0.6};
};

/// The paper's arm world. Throws ModelError when the URDF cannot be used.
std::unique_ptr<World> MakeArmWorld(const ArmWorldConfig& config = {});
std::unique_ptr<World> MakePointWorld(const PointWorldConfig& config = {});

/// The arm's home configuration (gripper down over the table).
Eigen::Matrix<double, 7, 1> ArmHome();

}  // namespace agrl::sim
