#pragma once
// A robot model loaded from URDF (urdfdom) with meshes (assimp): links,
// joints, inertials, collision and visual geometry as plain data. Units: SI
// (metres, kilograms, radians). Frames: each link's frame as in the URDF;
// poses are link -> parent (joint origins) or link -> world.

#include <Eigen/Geometry>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/error.h"

namespace agrl::sim {

/// A model file that cannot be used: the message names the file and what is wrong.
class ModelError : public base::Error {
 public:
  using base::Error::Error;
};

/// Triangles in some frame: positions, per-vertex normals, 3 indices per triangle.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  std::vector<uint32_t> indices;
  size_t num_triangles() const { return indices.size() / 3; }
  /// Appends `other` transformed by `pose`.
  void Append(const TriangleMesh& other, const Eigen::Isometry3d& pose);
};

/// An axis-aligned box centred at the origin; size = full extents (m).
TriangleMesh MakeBox(const Eigen::Vector3d& size);
/// A cylinder along z centred at the origin.
TriangleMesh MakeCylinder(double radius, double length, int segments = 32);
/// A UV sphere centred at the origin.
TriangleMesh MakeSphere(double radius, int rings = 12, int segments = 24);
/// Loads every mesh of a file (STL, OBJ, DAE, glTF, ...) into one, scaled,
/// in the file's own axes (a COLLADA file's up_axis is honoured: Z_UP as
/// written, Y_UP turned to z up, as ROS tools show them). `color`, when
/// given, gets the diffuse colour of the largest part's material (OBJ's
/// MTL, COLLADA's effects), or stays as it is when the file has none.
/// ModelError naming the file when it is missing or unreadable.
TriangleMesh LoadMesh(const std::string& path, const Eigen::Vector3d& scale,
                      Eigen::Vector4f* color = nullptr);

enum class ShapeType { kBox, kCylinder, kSphere, kMesh };

/// One piece of geometry in a link frame.
struct Shape {
  ShapeType type = ShapeType::kBox;
  /// box: extents x, y, z; cylinder: radius, length, 0; sphere: radius, 0, 0.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::string mesh_file;  ///< kMesh: the resolved path
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< shape -> link
  TriangleMesh mesh;  ///< tessellated (primitives) or loaded (meshes), in the shape frame
};

struct Visual {
  Shape shape;
  /// Linear RGB in [0, 1]: the URDF material's, else the mesh file's, else grey.
  Eigen::Vector4f rgba{0.7f, 0.7f, 0.72f, 1.0f};
};

struct Link {
  std::string name;
  double mass = 0;                                    ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< centre of mass in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the COM, link axes (kg m^2)
  std::vector<Visual> visuals;
  std::vector<Shape> collisions;
  int parent_joint = -1;  ///< -1 for the root
};

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent = -1;                                           ///< link index
  int child = -1;                                            ///< link index
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< child frame at q = 0 -> parent
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           ///< unit, in the child frame
  double lower = 0, upper = 0;  ///< position limits (rad or m); +-inf for continuous
  double velocity = 0;          ///< velocity limit (rad/s or m/s); 0 = none given
  double effort = 0;            ///< N m or N
  int dof = -1;                 ///< index in the configuration q; -1 for fixed and mimic joints
  /// <mimic>: this joint follows joint `mimic` (an index): q = multiplier * q_leader + offset.
  int mimic = -1;
  double mimic_multiplier = 1, mimic_offset = 0;
  /// The joint's position in configuration q.
  double Position(const std::vector<struct Joint>& joints, const double* q) const;
};

/// A tree of links and joints. joints are in topological order (a joint's
/// parent link is the root or the child of an earlier joint).
struct RobotModel {
  std::string name;
  std::string source;  ///< the URDF file
  std::vector<Link> links;
  std::vector<Joint> joints;
  int root = 0;
  int num_dofs = 0;
  std::vector<int> dof_joint;  ///< joint index of each dof

  int FindLink(const std::string& name) const;   ///< -1 when absent
  int FindJoint(const std::string& name) const;  ///< -1 when absent
};

/// Which colour a mesh visual gets.
enum class ColorSource {
  /// The URDF material's where the visual names one with a colour, else
  /// the mesh's own (one visual per material of the mesh file).
  kDefault,
  /// The URDF material's; a visual without one: the colour of the mesh's
  /// largest part.
  kUrdf,
  /// The mesh's own, one visual per material of the file (MTL, COLLADA,
  /// glTF), wherever the file has any; else the URDF material's.
  kMeshes,
};

struct LoadOptions {
  /// Directories searched for package://NAME/...: NAME is a subdirectory of one.
  std::vector<std::string> package_paths;
  ColorSource colors = ColorSource::kDefault;
};

/// A mesh file's parts by material: each part's triangles and diffuse
/// colour (has_color false where the file gives none).
struct MeshPart {
  TriangleMesh mesh;
  Eigen::Vector4f rgba{0.7f, 0.7f, 0.72f, 1.0f};
  bool has_color = false;
};
std::vector<MeshPart> LoadMeshParts(const std::string& path, const Eigen::Vector3d& scale);

/// Loads a URDF. Mesh paths are resolved relative to the URDF's directory,
/// package:// against options.package_paths. ModelError on any problem.
RobotModel LoadUrdf(const std::string& path, const LoadOptions& options = {});

/// Link poses (link -> world) for configuration q (size num_dofs), the root
/// at `base`. `poses` is resized to the number of links (no allocation when
/// it already has that size).
void ForwardKinematics(const RobotModel& model, const double* q, const Eigen::Isometry3d& base,
                       std::vector<Eigen::Isometry3d>* poses);

/// The 3 x num_dofs Jacobian of a point fixed to `link` (given in world
/// coordinates at the current poses): d(point)/dq, world frame.
void PointJacobian(const RobotModel& model, const std::vector<Eigen::Isometry3d>& poses, int link,
                   const Eigen::Vector3d& point, Eigen::Ref<Eigen::MatrixXd> jacobian);

}  // namespace agrl::sim
