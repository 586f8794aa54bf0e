// The URDF loader where real robots broke it: package:// URIs, a root
// link's inertial origin, <mimic> joints, COLLADA up axes, MTL colours; and
// the world built from such a robot agrees with the model's kinematics.

#include <gtest/gtest.h>

#include <cmath>

#include "sim/model.h"
#include "sim/world.h"
#include "tests/support/run.h"

namespace agrl::sim {
namespace {

std::string Data(const std::string& p) { return testing::SourceDir() + "/tests/sim/data/" + p; }

RobotModel Gizmo() {
  LoadOptions o;
  o.package_paths = {Data("pkg")};
  return LoadUrdf(Data("pkg/gizmo/gizmo.urdf"), o);
}

TEST(Loader, PackageUrisResolveThroughThePackagePath) {
  RobotModel m = Gizmo();
  EXPECT_EQ(m.links[m.FindLink("root")].visuals.at(0).shape.mesh_file,
            Data("pkg") + "/gizmo/meshes/block.obj");
  try {
    LoadUrdf(Data("pkg/gizmo/gizmo.urdf"));
    ADD_FAILURE() << "loaded without a package path";
  } catch (const ModelError& e) {
    EXPECT_NE(
        std::string(e.what()).find(
            "mesh 'package://gizmo/meshes/block.obj' not found in the package path ( none given )"),
        std::string::npos)
        << e.what();
  }
}

TEST(Loader, MimicJointsFollowAndAreNoDofs) {
  RobotModel m = Gizmo();
  EXPECT_EQ(m.num_dofs, 3);  // j1, j2, finger_a
  const Joint& b = m.joints[m.FindJoint("finger_b")];
  EXPECT_EQ(b.dof, -1);
  EXPECT_EQ(b.mimic, m.FindJoint("finger_a"));
  double q[3] = {0.3, -0.2, 0.03};
  std::vector<Eigen::Isometry3d> poses;
  ForwardKinematics(m, q, Eigen::Isometry3d::Identity(), &poses);
  Eigen::Vector3d a =
      poses[m.FindLink("hand")].inverse() * poses[m.FindLink("finger_a")].translation();
  Eigen::Vector3d c =
      poses[m.FindLink("hand")].inverse() * poses[m.FindLink("finger_b")].translation();
  EXPECT_NEAR(a.y(), 0.01 + 0.03, 1e-12);
  EXPECT_NEAR(c.y(), -0.01 - 0.03, 1e-12);
  // The Jacobian of a point on finger_b: d/dq of its position, numerically.
  int fb = m.FindLink("finger_b");
  Eigen::MatrixXd J(3, 3);
  PointJacobian(m, poses, fb, poses[fb].translation(), J);
  for (int k = 0; k < 3; ++k) {
    double h = 1e-6, qp[3] = {q[0], q[1], q[2]};
    qp[k] += h;
    std::vector<Eigen::Isometry3d> pp;
    ForwardKinematics(m, qp, Eigen::Isometry3d::Identity(), &pp);
    Eigen::Vector3d num = (pp[fb].translation() - poses[fb].translation()) / h;
    EXPECT_LT((num - J.col(k)).norm(), 1e-5) << "dof " << k;
  }
}

TEST(Loader, ColladaUpAxisAndMtlColours) {
  RobotModel m = Gizmo();
  const Link& arm = m.links[m.FindLink("arm")];
  // The same triangle, authored z up and y up: (0.1, 0, 0) and the apex
  // 0.2 up, in the link's z either way.
  const TriangleMesh& zu = arm.visuals.at(0).shape.mesh;
  const TriangleMesh& yu = arm.visuals.at(1).shape.mesh;
  ASSERT_EQ(zu.positions.size(), 3u);
  ASSERT_EQ(yu.positions.size(), 3u);
  float zmax_z = 0, zmax_y = 0;
  for (const auto& p : zu.positions) zmax_z = std::max(zmax_z, p.z());
  for (const auto& p : yu.positions) zmax_y = std::max(zmax_y, p.z());
  EXPECT_NEAR(zmax_z, 0.2f, 1e-6);  // Z_UP: as written
  EXPECT_NEAR(zmax_y, 0.0f, 1e-6);  // Y_UP: its y (0) becomes z; its z (0.2) becomes -y
  float ymin = 0;
  for (const auto& p : yu.positions) ymin = std::min(ymin, p.y());
  EXPECT_NEAR(ymin, -0.2f, 1e-6);
  // The OBJ has no URDF material: its MTL's diffuse colour is used.
  Eigen::Vector4f c = m.links[m.FindLink("root")].visuals.at(0).rgba;
  EXPECT_NEAR(c.x(), 0.9f, 1e-6);
  EXPECT_NEAR(c.y(), 0.4f, 1e-6);
  EXPECT_NEAR(c.z(), 0.1f, 1e-6);
}

// Colours of mesh visuals: by default the URDF material's where it gives
// one, else the mesh's own per material (MTL); colors: meshes takes the
// mesh's own everywhere; colors: urdf the URDF's (the largest part's colour
// where the URDF gives none).
TEST(Loader, MeshColoursFromTheUrdfOrTheMeshes) {
  const Eigen::Vector4f white(1, 1, 1, 1), red(0.8f, 0.1f, 0.1f, 1), blue(0.1f, 0.2f, 0.9f, 1);
  auto colours = [](const RobotModel& m, const std::string& link) {
    std::vector<Eigen::Vector4f> c;
    for (const Visual& v : m.links[m.FindLink(link)].visuals) c.push_back(v.rgba);
    return c;
  };
  auto near = [](const std::vector<Eigen::Vector4f>& a, const std::vector<Eigen::Vector4f>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if ((a[i] - b[i]).cwiseAbs().maxCoeff() > 1e-6f) return false;
    return true;
  };
  LoadOptions o;
  RobotModel d = LoadUrdf(Data("pkg/gizmo/colors.urdf"), o);
  EXPECT_TRUE(near(colours(d, "base"), {white}));
  EXPECT_TRUE(near(colours(d, "arm"), {red, blue}));
  // The parts together are the whole mesh.
  const auto& arm = d.links[d.FindLink("arm")].visuals;
  EXPECT_EQ(arm[0].shape.mesh.num_triangles() + arm[1].shape.mesh.num_triangles(), 5u);
  o.colors = ColorSource::kMeshes;
  RobotModel m = LoadUrdf(Data("pkg/gizmo/colors.urdf"), o);
  EXPECT_TRUE(near(colours(m, "base"), {red, blue}));
  EXPECT_TRUE(near(colours(m, "arm"), {red, blue}));
  o.colors = ColorSource::kUrdf;
  RobotModel u = LoadUrdf(Data("pkg/gizmo/colors.urdf"), o);
  EXPECT_TRUE(near(colours(u, "base"), {white}));
  EXPECT_TRUE(near(colours(u, "arm"), {blue}));  // the largest part: 3 triangles of 5
}

// A root link whose inertial origin is off its frame: Bullet's link poses
// agree with the model's forward kinematics (the base is placed at the
// centre of mass), and so does the mimic finger.
TEST(Loader, BulletAgreesWithTheModelWithARootInertialOffsetAndMimics) {
  SceneSpec s = PaperScene(RobotSpec::Type::kUrdf, Data("pkg/gizmo/gizmo.urdf"));
  s.source = "gizmo scene";
  s.robot.package_paths = {Data("pkg")};
  s.robot.tip = "tip";
  s.robot.joints = {"j1", "j2", "finger_a"};
  s.robot.home = {0.2, 0.1, 0.02};
  s.robot.base =
      Eigen::Translation3d(0.7, 0.1, 0.3) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ());
  s.robot.min_start_height = 0.05;
  s.robot.start_spread = 0.1;
  s.regions.resize(1);  // within the small robot's reach
  s.regions[0].shape = RegionShape::kSphere;
  s.regions[0].radius = 0.03;
  s.regions[0].sampled = false;
  s.regions[0].at = Eigen::Vector3d(0.85, 0.15, 0.35);
  std::unique_ptr<World> w = MakeWorld(s);
  ASSERT_EQ(w->action_size(), 3);
  w->Reset(3);
  std::vector<double> a = {0.4, -0.3, 0.01};
  for (int t = 0; t < 5; ++t) w->Step(a.data());
  std::vector<double> q;
  w->Configuration(&q);
  std::vector<Eigen::Isometry3d> fk;
  ForwardKinematics(*w->model(), q.data(), w->base(), &fk);
  std::vector<Eigen::Isometry3d> bullet = w->PhysicsLinkPoses();
  ASSERT_EQ(bullet.size(), fk.size());
  for (size_t l = 0; l < fk.size(); ++l) {
    EXPECT_LT((bullet[l].translation() - fk[l].translation()).norm(), 1e-9)
        << w->model()->links[l].name;
    EXPECT_LT((bullet[l].linear() - fk[l].linear()).norm(), 1e-9) << w->model()->links[l].name;
  }
  // Products of inertia are kept: Bullet's diagonal inertia along the
  // principal axes is the URDF's full tensor (here in world axes).
  std::vector<Eigen::Matrix3d> inertia = w->PhysicsInertias();
  ASSERT_EQ(inertia.size(), fk.size());
  for (size_t l = 0; l < fk.size(); ++l) {
    const Link& k = w->model()->links[l];
    if (k.parent_joint < 0 || k.mass <= 0) continue;
    Eigen::Matrix3d want = fk[l].linear() * k.inertia * fk[l].linear().transpose();
    EXPECT_LT((inertia[l] - want).norm(), 1e-12 + 1e-9 * want.norm()) << k.name << "\n"
                                                                      << inertia[l] << "\n"
                                                                      << want;
  }
  const Link& arm = w->model()->links[static_cast<size_t>(w->model()->FindLink("arm"))];
  EXPECT_GT(std::abs(arm.inertia(0, 1)), 1e-4);  // the case under test
}

}  // namespace
}  // namespace agrl::sim
