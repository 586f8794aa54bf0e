#include "sim/model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/support/run.h"

namespace agrl::sim {
namespace {

namespace fs = std::filesystem;

std::string Src(const std::string& p) { return testing::SourceDir() + "/" + p; }

TEST(Model, BaxterArmHasBaxtersJoints) {
  RobotModel m = LoadUrdf(Src("assets/robots/baxter_arm/baxter_arm.urdf"));
  ASSERT_EQ(m.num_dofs, 7);
  const char* names[] = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
  // Published limits of Baxter's arm joints (rad).
  const double lower[] = {-1.70167993878, -2.147,         -3.05417993878, -0.05,
                          -3.059,         -1.57079632679, -3.059};
  const double upper[] = {1.70167993878, 1.047, 3.05417993878, 2.618, 3.059, 2.094, 3.059};
  for (int d = 0; d < 7; ++d) {
    const Joint& j = m.joints[m.dof_joint[d]];
    EXPECT_EQ(j.name, names[d]);
    EXPECT_EQ(j.type, JointType::kRevolute);
    EXPECT_DOUBLE_EQ(j.lower, lower[d]);
    EXPECT_DOUBLE_EQ(j.upper, upper[d]);
    EXPECT_TRUE(j.axis.isApprox(Eigen::Vector3d::UnitZ()));
  }
  // Link offsets: the upper arm is 0.27035 + 0.102 + 0.26242 m (the DH d3 = 0.36442 + 0.26242).
  EXPECT_NEAR(m.joints[m.FindJoint("s1")].origin.translation().z(), 0.27035, 1e-12);
  EXPECT_NEAR(m.joints[m.FindJoint("e1")].origin.translation().z(), 0.26242, 1e-12);
  EXPECT_NEAR(m.joints[m.FindJoint("w1")].origin.translation().z(), 0.2707, 1e-12);
  int hand = m.FindLink("hand");
  ASSERT_GE(hand, 0);
  ASSERT_EQ(m.links[hand].visuals.size(), 1u);
  EXPECT_EQ(m.links[hand].visuals[0].shape.type, ShapeType::kMesh);
  EXPECT_GT(m.links[hand].visuals[0].shape.mesh.num_triangles(), 20u);
  EXPECT_GE(m.FindLink("gripper_tip"), 0);
}

TEST(Model, OtherArmWithPrismaticFixedAndPackageMesh) {
  LoadOptions o;
  o.package_paths = {Src("tests/sim/fixtures")};
  RobotModel m = LoadUrdf(Src("tests/sim/fixtures/arm4.urdf"), o);
  EXPECT_EQ(m.name, "arm4");
  EXPECT_EQ(m.num_dofs, 4);
  EXPECT_EQ(m.joints[m.FindJoint("slide")].type, JointType::kPrismatic);
  EXPECT_EQ(m.joints[m.FindJoint("tool")].type, JointType::kFixed);
  EXPECT_EQ(m.joints[m.FindJoint("roll")].type, JointType::kContinuous);
  EXPECT_TRUE(std::isinf(m.joints[m.FindJoint("roll")].upper));
  const Shape& finger = m.links[m.FindLink("l4")].visuals[0].shape;
  EXPECT_EQ(finger.type, ShapeType::kMesh);
  EXPECT_EQ(finger.mesh.num_triangles(), 3u);
  EXPECT_FLOAT_EQ(finger.mesh.positions[1].x(), 0.04f);  // scaled by 2
  EXPECT_EQ(m.links[m.FindLink("l1")].visuals[0].rgba, Eigen::Vector4f(0, 0, 1, 1));
  // FK: yaw 90 deg, pitch 0, slide 0.05: the tool at (0, 0.2 + 0.05 + 0.03 + 0.05, 0.4).
  double q[4] = {M_PI / 2, 0, 0.05, 0.3};
  std::vector<Eigen::Isometry3d> poses;
  ForwardKinematics(m, q, Eigen::Isometry3d::Identity(), &poses);
  Eigen::Vector3d tool = poses[m.FindLink("tool0")].translation();
  EXPECT_NEAR(tool.x(), 0, 1e-12);
  EXPECT_NEAR(tool.y(), 0.33, 1e-12);
  EXPECT_NEAR(tool.z(), 0.4, 1e-12);
}

TEST(Model, JacobianMatchesFiniteDifferences) {
  LoadOptions o;
  o.package_paths = {Src("tests/sim/fixtures")};
  for (const std::string& urdf :
       {Src("assets/robots/baxter_arm/baxter_arm.urdf"), Src("tests/sim/fixtures/arm4.urdf")}) {
    RobotModel m = LoadUrdf(urdf, o);
    int tip = static_cast<int>(m.links.size()) - 1;
    Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(m.num_dofs, 0.1, 0.7);
    std::vector<Eigen::Isometry3d> poses, p2;
    ForwardKinematics(m, q.data(), Eigen::Isometry3d::Identity(), &poses);
    Eigen::MatrixXd J(3, m.num_dofs);
    PointJacobian(m, poses, tip, poses[tip].translation(), J);
    for (int d = 0; d < m.num_dofs; ++d) {
      const double h = 1e-6;
      Eigen::VectorXd qp = q, qm = q;
      qp[d] += h;
      qm[d] -= h;
      ForwardKinematics(m, qp.data(), Eigen::Isometry3d::Identity(), &p2);
      Eigen::Vector3d a = p2[tip].translation();
      ForwardKinematics(m, qm.data(), Eigen::Isometry3d::Identity(), &p2);
      Eigen::Vector3d fd = (a - p2[tip].translation()) / (2 * h);
      EXPECT_LT((fd - J.col(d)).norm(), 1e-7) << urdf << " dof " << d;
    }
  }
}

class ModelErrors : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::TempDir(); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    std::string p = dir_ + "/" + name;
    std::ofstream(p) << text;
    return p;
  }
  std::string Error(const std::string& path, const LoadOptions& o = {}) {
    try {
      LoadUrdf(path, o);
    } catch (const ModelError& e) {
      return e.what();
    }
    return "no error";
  }
  std::string dir_;
};

TEST_F(ModelErrors, ExactMessages) {
  EXPECT_EQ(Error(dir_ + "/none.urdf"), dir_ + "/none.urdf: error: cannot read the URDF file");
  std::string bad = Write("bad.urdf", "<robot name='x'><link name='a'></robot>");
  EXPECT_EQ(Error(bad).rfind(bad + ": error: not a valid URDF", 0), 0u) << Error(bad);
  std::string mesh = Write("mesh.urdf",
                           "<robot name='x'><link name='a'><visual><geometry><mesh "
                           "filename='meshes/missing.stl'/></geometry></visual></link></robot>");
  EXPECT_EQ(
      Error(mesh),
      dir_ + "/meshes/missing.stl: error: mesh file not found (mesh of link 'a' in " + mesh + ")");
  std::string pkg = Write("pkg.urdf",
                          "<robot name='x'><link name='a'><visual><geometry><mesh "
                          "filename='package://nope/m.stl'/></geometry></visual></link></robot>");
  EXPECT_EQ(Error(pkg), pkg +
                            ": error: link 'a': mesh 'package://nope/m.stl' not found in the "
                            "package path ( none given )");
  std::string junk = Write("junk.obj", "this is not a mesh\n");
  std::string bad_mesh = Write("badmesh.urdf",
                               "<robot name='x'><link name='a'><visual><geometry><mesh "
                               "filename='junk.obj'/></geometry></visual></link></robot>");
  EXPECT_EQ(Error(bad_mesh).rfind(junk + ": error: ", 0), 0u) << Error(bad_mesh);
  std::string floating =
      Write("float.urdf",
            "<robot name='x'><link name='a'/><link name='b'/><joint name='j' "
            "type='floating'><parent link='a'/><child link='b'/></joint></robot>");
  EXPECT_EQ(Error(floating), floating +
                                 ": error: joint 'j' is floating or planar; expected "
                                 "revolute, continuous, prismatic or fixed");
}

TEST_F(ModelErrors, MeshFormats) {
  // A triangle in four formats assimp reads.
  Write("t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  Write("t.stl",
        "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
        "endloop\nendfacet\nendsolid t\n");
  Write(
      "t.dae",
      "<?xml version=\"1.0\"?><COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" "
      "version=\"1.4.1\"><asset><unit meter=\"1\"/><up_axis>Z_UP</up_axis></asset>"
      "<library_geometries><geometry id=\"g\"><mesh><source id=\"p\"><float_array id=\"pa\" "
      "count=\"9\">0 0 0 1 0 0 0 1 0</float_array><technique_common><accessor source=\"#pa\" "
      "count=\"3\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" "
      "type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor></technique_common></source>"
      "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices><triangles "
      "count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 1 2</p></triangles>"
      "</mesh></geometry></library_geometries><library_visual_scenes><visual_scene id=\"s\"><node "
      "id=\"n\"><instance_geometry "
      "url=\"#g\"/></node></visual_scene></library_visual_scenes><scene>"
      "<instance_visual_scene url=\"#s\"/></scene></COLLADA>\n");
  // glTF 2.0 with the three positions in a base64 data URI.
  Write(
      "t.gltf",
      "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{"
      "\"mesh\":0}],"
      "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],"
      "\"buffers\":[{\"uri\":\"data:application/"
      "octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA\",\"byteLength\":36}],"
      "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":36}],"
      "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\","
      "\"max\":[1,1,0],\"min\":[0,0,0]}]}\n");
  for (const char* f : {"t.obj", "t.stl", "t.dae", "t.gltf"}) {
    TriangleMesh m = LoadMesh(dir_ + "/" + f, Eigen::Vector3d::Ones());
    EXPECT_EQ(m.num_triangles(), 1u) << f;
    float maxx = 0;
    for (const auto& p : m.positions) maxx = std::max(maxx, p.x());
    EXPECT_FLOAT_EQ(maxx, 1.0f) << f;
  }
}

TEST(Model, PrimitivesAreClosedAndOutward) {
  for (const TriangleMesh& m :
       {MakeBox({0.2, 0.4, 0.6}), MakeCylinder(0.1, 0.3), MakeSphere(0.2)}) {
    // Divergence theorem: the signed volume of a closed outward mesh is positive.
    double vol = 0;
    for (size_t t = 0; t < m.indices.size(); t += 3) {
      Eigen::Vector3d a = m.positions[m.indices[t]].cast<double>(),
                      b = m.positions[m.indices[t + 1]].cast<double>(),
                      c = m.positions[m.indices[t + 2]].cast<double>();
      vol += a.dot(b.cross(c)) / 6;
    }
    EXPECT_GT(vol, 0);
  }
  EXPECT_NEAR(
      [] {
        TriangleMesh b = MakeBox({0.2, 0.4, 0.6});
        double v = 0;
        for (size_t t = 0; t < b.indices.size(); t += 3)
          v += b.positions[b.indices[t]].cast<double>().dot(
                   b.positions[b.indices[t + 1]].cast<double>().cross(
                       b.positions[b.indices[t + 2]].cast<double>())) /
               6;
        return v;
      }(),
      0.048, 1e-6);
}

}  // namespace
}  // namespace agrl::sim
