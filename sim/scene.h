#pragma once
// A scene as plain data: the robot, the table and the named regions a task
// talks about. Worlds are built from it (MakeWorld), media draws what it
// describes, and the task library reads it from YAML. The paper's world is
// PaperScene(); assets/scenes/paper.yaml writes the same thing down.
//
// Frames: world, z up, the table top at z = 0; metres, radians.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace agrl::sim {

/// A scene that cannot be used: the message names the scene and what is wrong.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class RegionShape { kDisk, kSphere, kBox };
enum class RegionRole { kTarget, kObstacle };

/// One named region. Its features: dist_<name> (see RegionDistance) and
/// <name>_x|y|z (the region's centre minus the gripper); its predicate,
/// true inside the shape: DefaultPredicate().
struct RegionSpec {
  std::string name;
  RegionShape shape = RegionShape::kDisk;
  double radius = 0.05;                            ///< disk, sphere (m)
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box: full extents (m)
  Eigen::Vector3f color{0.5f, 0.5f, 0.5f};         ///< linear RGB in [0, 1]
  RegionRole role = RegionRole::kTarget;
  /// Fixed centre (`at`; a disk lies on the table: z = 0), or sampled
  /// uniformly from the box sample_lo..sample_hi at every reset.
  bool sampled = false;
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  Eigen::Vector3d sample_lo = Eigen::Vector3d::Zero(), sample_hi = Eigen::Vector3d::Zero();
  /// The radius of a sphere around the centre that holds the shape.
  double BoundingRadius() const;
};

struct RobotSpec {
  enum class Type { kUrdf, kPoint };
  Type type = Type::kUrdf;
  // A URDF robot (joint velocities).
  std::string urdf;                        ///< resolved path
  std::vector<std::string> package_paths;  ///< for package:// URIs
  /// Mesh visuals' colours: "urdf", "meshes" or "" (the URDF material's
  /// where the visual names one with a colour, else the mesh's own).
  std::string colors;
  std::string tip = "gripper_tip";                         ///< the link whose point is the gripper
  Eigen::Vector3d tip_offset = Eigen::Vector3d::Zero();    ///< in the tip link's frame
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  ///< root link -> world
  /// Actuated joints by name, in action order; empty: the movable joints
  /// from the root to the tip. Other movable joints are held at home.
  std::vector<std::string> joints;
  /// Home configuration of the actuated joints (rad or m); empty: solved
  /// (the tip above the middle of the regions, see sim/ik.h).
  std::vector<double> home;
  /// reset: home +- spread (rad), inside the limits; < 0: derived from the
  /// robot (the tip's spread around home in proportion to the regions'
  /// area, as the paper's 0.45 rad gives Baxter).
  double start_spread = -1;
  double min_start_height = 0.12;   ///< reset: the tip at least this far above the table (m)
  double max_joint_velocity = 1.0;  ///< rad/s: the action clip
  double physics_hz = 240;
  int solver_iterations =
      4;  // measured: worst velocity error 2.5 % (10 iterations: 1.1 %, 13 % slower)
  double motor_max_impulse = 50;  ///< per joint, per physics step (N m s)
  // The point robot (velocities, no physics).
  double max_speed = 0.5;                  ///< m/s per axis: the action clip
  Eigen::Vector3d lower{0.3, -0.35, 0.0};  ///< the box the point stays in
  Eigen::Vector3d upper{1.05, 0.6, 0.6};
  /// The point rests on the table (z >= 0) instead of ending the episode
  /// there, unless this is set (the arm's rule; off for quick experiments).
  bool terminate_at_table = false;
};

struct TableSpec {
  Eigen::Vector2d size{1.2, 1.6};     ///< m, x and y extents of the top
  Eigen::Vector2d center{0.75, 0.1};  ///< m; the top is at z = 0
};

/// A camera view a scene file sets (`camera: {NAME: {...}}`): a preset's
/// name (iso, front, side, top) overrides what it gives of that view; a new
/// name is a view of its own and gives eye and target. Rendering only: not
/// part of a scene's identity.
struct CameraSpec {
  std::string name;
  std::optional<Eigen::Vector3d> eye, target, up;  ///< world frame (m)
  std::optional<double> fov;                       ///< vertical field of view, degrees
};

/// Whether `name` can name a view: letters, digits, _ and -, 1 to 40 of them.
inline bool IsViewName(const std::string& name) {
  return !name.empty() && name.size() <= 40 &&
         name.find_first_not_of(
             "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") ==
             std::string::npos;
}

struct SceneSpec {
  std::string source = "the paper's scene";  ///< the file (or a description) for messages
  RobotSpec robot;
  TableSpec table;
  std::vector<RegionSpec> regions;
  double min_separation = 0.14;  ///< between region centres (m), and never overlapping
  double control_hz = 20;
  int horizon = 100;
  /// Reset when the gripper is lower than this above the table (m). The
  /// disks lie on the table and the predicates ask for 5 cm: 1 cm leaves
  /// them reachable.
  double table_margin = 0.01;
  std::vector<CameraSpec> cameras;

  int FindRegion(const std::string& name) const;  ///< -1 when absent
};

/// The paper's world: Baxter's left arm (`urdf`, resolved by the caller) or
/// the point robot, and the red, green and blue disks (5 cm) sampled on the
/// table 14 cm apart.
SceneSpec PaperScene(RobotSpec::Type robot, const std::string& urdf = "");

/// dist_<name> for `rel` = the centre minus the gripper: the distance
/// to the centre for disks (a disk is touched within its radius of its
/// centre: a half ball on the table) and spheres; the signed distance to
/// the surface for boxes (negative inside).
double RegionDistance(const RegionSpec& r, const Eigen::Vector3d& rel);
/// The predicate of a region, true inside its shape: "dist_<name> < radius"
/// (disk, sphere) or "dist_<name> < 0" (box).
std::string DefaultPredicate(const RegionSpec& r);

/// Feature names: j0..j{n-1}, dist_<region>..., <region>_x|y|z...,
/// gripper_x, gripper_y, gripper_z, height.
std::vector<std::string> SceneFeatureNames(const SceneSpec& scene, int num_joints);

namespace internal {
/// Where a robot can reach: within `radius` of `centre` (its first actuated
/// joint), a bound from the lengths of the links from there to the tip.
struct Reach {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0;
  std::string joint;  ///< the first actuated joint, for messages
};
/// Region centres for one reset: fixed ones as given, sampled ones drawn in
/// file order, redrawn until no two are closer than min_separation or
/// overlap and (with `reach`) each is within reach. SceneError after many
/// attempts, naming the cause.
void PlaceRegions(const SceneSpec& scene, std::mt19937_64& rng, Eigen::Vector3d* centres,
                  const Reach* reach = nullptr);
/// The features after the joints.
void WriteRegionFeatures(const SceneSpec& scene, const Eigen::Vector3d& gripper,
                         const Eigen::Vector3d* centres, double* out);
/// True when p is inside an obstacle region.
bool InsideObstacle(const SceneSpec& scene, const Eigen::Vector3d* centres,
                    const Eigen::Vector3d& p);
}  // namespace internal

}  // namespace agrl::sim
