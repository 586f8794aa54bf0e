#include "sim/ik.h"

#include <gtest/gtest.h>

#include "sim/world.h"
#include "tests/support/run.h"

namespace agrl::sim {
namespace {

std::string Robot(const std::string& name) {
  return testing::SourceDir() + "/assets/robots/" + name + "/" + name + ".urdf";
}

// A UR5 at the table's near edge as in assets/scenes/ur5.yaml, no home.
SceneSpec Ur5(const Eigen::Vector3d& region) {
  SceneSpec s = PaperScene(RobotSpec::Type::kUrdf, Robot("ur5_arm"));
  s.robot.tip = "tool_tip";
  s.robot.joints.clear();
  s.robot.home.clear();
  s.robot.start_spread = -1;
  s.robot.base.translation() = Eigen::Vector3d(0.2, 0.1, 0.0);
  s.regions.resize(1);
  s.regions[0].sampled = false;
  s.regions[0].at = region;
  return s;
}

TEST(Ik, ReachesAPointInsideTheWorkspaceAndNotOneOutside) {
  RobotModel m = LoadUrdf(Robot("ur5_arm"));
  std::vector<int> dofs;
  for (int d = 0; d < m.num_dofs; ++d) dofs.push_back(d);
  TableSpec table;
  TipChain chain(m, Eigen::Isometry3d::Identity(), dofs, m.FindLink("tool_tip"),
                 Eigen::Vector3d::Zero(), Eigen::VectorXd::Zero(m.num_dofs), &table);
  ReachResult in = ReachPoint(chain, Eigen::Vector3d(0.5, 0.2, 0.1));
  ASSERT_TRUE(in.reached);
  EXPECT_LT((chain.Tip(in.q) - Eigen::Vector3d(0.5, 0.2, 0.1)).norm(), 0.01);
  EXPECT_GE(chain.Clearance(in.q), 0.0);
  ReachResult out = ReachPoint(chain, Eigen::Vector3d(1.25, 0.0, 0.1));
  EXPECT_FALSE(out.reached);
  EXPECT_GT(out.closest, 0.1);  // the UR5 reaches about 1 m from its shoulder, tool included
  // The same start, the same answer.
  EXPECT_EQ(ReachPoint(chain, Eigen::Vector3d(0.5, 0.2, 0.1)).q, in.q);
}

// The reach check by IK: a region 1.2 m from the UR5's shoulder is within
// its summed link lengths (1.34 m) but out of its real reach, and refused;
// one at 0.6 m is accepted.
TEST(Ik, TheReachCheckRefusesARegionBeyondTheUr5sRealReach) {
  try {
    MakeWorld(Ur5(Eigen::Vector3d(1.4, 0.1, 0.0)));
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(
        std::string(e.what()).find("region 'red' is out of reach: the tip comes no closer than"),
        std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(MakeWorld(Ur5(Eigen::Vector3d(0.7, 0.1, 0.0))));
}

// The conditioning the solved home and the demonstrator's diagnosis share.
TEST(Ik, SingularValueRatioIsOneWhenEvenAndZeroAtASingularity) {
  EXPECT_DOUBLE_EQ(SingularValueRatio(Eigen::MatrixXd::Identity(3, 3)), 1.0);
  Eigen::MatrixXd J(3, 3);
  J << 2, 0, 0, 0, 1, 0, 0, 0, 0.5;
  EXPECT_DOUBLE_EQ(SingularValueRatio(J), 0.25);
  J.col(2) = J.col(0);  // two joints that move the tip alike
  J(2, 2) = 0;
  EXPECT_NEAR(SingularValueRatio(J), 0.0, 1e-12);
  EXPECT_EQ(SingularValueRatio(Eigen::MatrixXd::Zero(3, 4)), 0.0);
  EXPECT_EQ(SingularValueRatio(Eigen::MatrixXd(3, 0)), 0.0);
}

}  // namespace
}  // namespace agrl::sim
