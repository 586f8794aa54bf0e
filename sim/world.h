#pragma once
// The worlds a task runs in, built from a scene (sim/scene.h): a URDF robot
// on a table among named regions (Bullet), or a point robot among them (no
// physics). Each world owns its RNG, seeded at every Reset; same seed, same
// trajectory, bit for bit. Frames: world, z up, the table top at z = 0;
// metres, radians.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/model.h"
#include "sim/scene.h"

namespace agrl::sim {

/// Why an episode ended.
struct StepResult {
  bool terminated = false;  ///< the gripper came too close to the table
  bool truncated = false;   ///< the horizon was reached
  bool done() const { return terminated || truncated; }
};

/// One named block of the observation vector (robomimic's obs/<key>).
struct ObsKey {
  std::string name;
  int size = 0;
};

/// Everything a renderer needs of one instant, as plain values.
struct SceneState {
  std::vector<Eigen::Isometry3d> link_poses;  ///< per model link (empty for the point world)
  Eigen::Vector3d gripper = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> regions;  ///< centres, in the scene's order
};

class World {
 public:
  virtual ~World() = default;

  virtual std::string name() const = 0;  ///< "arm" (a URDF robot) or "point"
  /// What the world was built from.
  virtual const SceneSpec& scene() const = 0;
  virtual int observation_size() const = 0;
  virtual int action_size() const = 0;
  /// Per-component action bound: actions are clipped to [-limit, limit].
  virtual double action_limit() const = 0;
  /// Names of the observation components, in order.
  virtual const std::vector<std::string>& observation_names() const = 0;
  /// The same components as named blocks, in order (the robot's own state,
  /// then <region>_rel for each region); their sizes add up to
  /// observation_size(). Demonstration files store one dataset per block.
  virtual const std::vector<ObsKey>& observation_keys() const = 0;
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
  /// The centre of region i (the scene's order) in this episode.
  virtual Eigen::Vector3d region(int i) const = 0;
  int num_regions() const { return static_cast<int>(scene().regions.size()); }

  /// The full state (actuated joints and their velocities or the point,
  /// region centres, step counter) and its restoration (SceneError when
  /// the size is wrong).
  virtual std::vector<double> SaveState() const = 0;
  virtual void RestoreState(const std::vector<double>& state) = 0;

  /// This instant as a renderer needs it (scene() is what the world was built from).
  virtual SceneState Snapshot() const = 0;
  /// The robot model (nullptr for the point world) and its gripper link.
  virtual const RobotModel* model() const { return nullptr; }
  virtual int tip_link() const { return -1; }
  /// The gripper point in the tip link's frame.
  virtual Eigen::Vector3d tip_offset() const { return Eigen::Vector3d::Zero(); }
  /// The model's full configuration (every dof, held joints included).
  virtual void Configuration(std::vector<double>* q) const { q->clear(); }
  /// The model dof of each action component (empty for the point world).
  virtual const std::vector<int>& actuated_dofs() const {
    static const std::vector<int> none;
    return none;
  }
  /// The home configuration of the actuated joints (empty for the point world).
  virtual const std::vector<double>& home() const { return actuated_dofs_home_none(); }
  /// The robot's root pose in the world.
  virtual Eigen::Isometry3d base() const { return Eigen::Isometry3d::Identity(); }
  /// The physics engine's own link poses (link -> world), to check the
  /// model's kinematics against; empty for the point world.
  virtual std::vector<Eigen::Isometry3d> PhysicsLinkPoses() const { return {}; }
  /// The physics engine's inertia tensor of each link about its centre of
  /// mass, in world axes (zero for the fixed base); empty for the point world.
  virtual std::vector<Eigen::Matrix3d> PhysicsInertias() const { return {}; }

  /// Seconds per control step.
  virtual double control_period() const = 0;

 private:
  static const std::vector<double>& actuated_dofs_home_none() {
    static const std::vector<double> none;
    return none;
  }
};

/// The world of a scene: the URDF robot's (Bullet) or the point robot's.
/// SceneError when the scene cannot be built (ModelError for the URDF).
std::unique_ptr<World> MakeWorld(const SceneSpec& scene);
/// The two kinds MakeWorld chooses from by scene.robot.type.
std::unique_ptr<World> MakeArmWorld(const SceneSpec& scene);
std::unique_ptr<World> MakePointWorld(const SceneSpec& scene);

}  // namespace agrl::sim
