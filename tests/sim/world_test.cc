#include "sim/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/support/run.h"

namespace agrl::sim {
namespace {

std::unique_ptr<World> Arm() {
  return MakeWorld(PaperScene(RobotSpec::Type::kUrdf,
                              testing::SourceDir() + "/assets/robots/baxter_arm/baxter_arm.urdf"));
}
std::unique_ptr<World> Point() { return MakeWorld(PaperScene(RobotSpec::Type::kPoint)); }

// One episode of seeded random actions, as the rows of features.
std::vector<std::vector<double>> Episode(World& w, uint64_t seed) {
  w.Reset(seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-w.action_limit(), w.action_limit());
  std::vector<std::vector<double>> rows;
  std::vector<double> f(w.feature_names().size()), a(w.action_size());
  for (int t = 0; t < 40; ++t) {
    w.Features(f.data());
    rows.push_back(f);
    for (double& x : a) x = u(rng);
    if (w.Step(a.data()).done()) break;
  }
  return rows;
}

TEST(World, SameSeedIsBitIdenticalDifferentSeedsDiffer) {
  for (auto make : {+[] { return Arm(); }, +[] { return Point(); }}) {
    std::unique_ptr<World> a = make(), b = make();
    auto ea = Episode(*a, 7);
    Episode(*b, 3);  // a different history first must not matter
    auto eb = Episode(*b, 7);
    ASSERT_EQ(ea, eb) << a->name();
    EXPECT_NE(Episode(*a, 8), ea) << a->name();
  }
}

TEST(World, ObservationsAndFeatures) {
  std::unique_ptr<World> w = Arm();
  EXPECT_EQ(w->observation_size(), 16);
  EXPECT_EQ(w->action_size(), 7);
  ASSERT_EQ(w->feature_names().size(), 23u);
  EXPECT_EQ(w->feature_names()[0], "j0");
  EXPECT_EQ(w->feature_names()[7], "dist_red");
  EXPECT_EQ(w->feature_names()[10], "red_x");
  EXPECT_EQ(w->feature_names()[22], "height");
  w->Reset(5);
  std::vector<double> obs(16), f(23);
  w->Observe(obs.data());
  w->Features(f.data());
  Eigen::Vector3d g = w->gripper();
  for (int d = 0; d < w->num_regions(); ++d) {
    Eigen::Vector3d rel = w->region(d) - g;
    EXPECT_DOUBLE_EQ(obs[7 + 3 * d], rel.x());
    EXPECT_DOUBLE_EQ(f[7 + d], rel.norm());
  }
  EXPECT_DOUBLE_EQ(f[22], g.z());
  EXPECT_EQ(Point()->observation_size(), 12);
}

// The observation's named blocks, as demonstration files store them: the
// robot's own state first, then one block per region, covering every
// component once.
TEST(World, ObservationKeysCoverTheObservationInOrder) {
  struct Want {
    std::unique_ptr<World> world;
    std::vector<std::pair<std::string, int>> keys;
  };
  Want wants[] = {
      {Arm(), {{"joint_pos", 7}, {"red_rel", 3}, {"green_rel", 3}, {"blue_rel", 3}}},
      {Point(), {{"gripper_pos", 3}, {"red_rel", 3}, {"green_rel", 3}, {"blue_rel", 3}}}};
  for (const Want& want : wants) {
    const World& w = *want.world;
    const std::vector<ObsKey>& keys = w.observation_keys();
    ASSERT_EQ(keys.size(), want.keys.size()) << w.name();
    int total = 0;
    for (size_t i = 0; i < keys.size(); ++i) {
      EXPECT_EQ(keys[i].name, want.keys[i].first) << w.name();
      EXPECT_EQ(keys[i].size, want.keys[i].second) << w.name() << " " << keys[i].name;
      total += keys[i].size;
    }
    EXPECT_EQ(total, w.observation_size()) << w.name();
    // A region's block starts where its first component is named.
    const int red = keys[0].size;
    EXPECT_EQ(w.observation_names()[red], "red_x") << w.name();
  }
}

TEST(World, KinematicsMatchBulletsLinkPoses) {
  std::unique_ptr<World> w = Arm();
  std::vector<double> a = {0.4, -0.3, 0.5, 0.6, -0.7, 0.8, 0.9};
  for (int seed = 0; seed < 5; ++seed) {
    w->Reset(seed);
    for (int t = 0; t < 5; ++t) w->Step(a.data());
    SceneState s = w->Snapshot();
    std::vector<Eigen::Isometry3d> bullet = w->PhysicsLinkPoses();
    ASSERT_EQ(bullet.size(), s.link_poses.size());
    for (size_t l = 0; l < bullet.size(); ++l) {
      EXPECT_LT((bullet[l].translation() - s.link_poses[l].translation()).norm(), 1e-9) << l;
      EXPECT_LT((bullet[l].linear() - s.link_poses[l].linear()).norm(), 1e-9) << l;
    }
  }
}

TEST(World, JointLimitsRespected) {
  std::unique_ptr<World> w = Arm();
  const RobotModel& m = *w->model();
  for (int seed = 0; seed < 10; ++seed) {
    w->Reset(seed);
    std::vector<double> a(7);
    for (int i = 0; i < 7; ++i) a[i] = (seed + i) % 2 ? 1.0 : -1.0;  // drive into the limits
    for (int t = 0; t < 100; ++t) {
      std::vector<double> s = w->SaveState();
      for (int d = 0; d < 7; ++d) {
        const Joint& j = m.joints[m.dof_joint[d]];
        ASSERT_GE(s[d], j.lower - 1e-3) << j.name;
        ASSERT_LE(s[d], j.upper + 1e-3) << j.name;
      }
      if (w->Step(a.data()).done()) break;
    }
  }
}

// Commanded joint velocities are tracked within 5 % (in fact about 1 %):
// the command is applied as the joint velocity at each control step and the
// motors hold it through the 12 physics substeps.
TEST(World, VelocityTrackingWithinFivePercent) {
  std::unique_ptr<World> w = Arm();
  const RobotModel& m = *w->model();
  double worst = 0;
  for (int seed = 0; seed < 20; ++seed) {
    w->Reset(seed);
    double a[7];
    for (int i = 0; i < 7; ++i) a[i] = ((seed * 7 + i) % 5 - 2) * 0.2 + 0.1;
    for (int t = 0; t < 10; ++t) {
      std::vector<double> s0 = w->SaveState();
      if (w->Step(a).done()) break;
      std::vector<double> s1 = w->SaveState();
      for (int i = 0; i < 7; ++i) {
        const Joint& j = m.joints[m.dof_joint[i]];
        if (s1[i] <= j.lower + 0.06 || s1[i] >= j.upper - 0.06) continue;  // held by a limit
        double v = (s1[i] - s0[i]) / w->control_period();
        worst = std::max(worst, std::fabs(v - a[i]) / std::fabs(a[i]));
      }
    }
  }
  EXPECT_LT(worst, 0.05);
}

TEST(World, DisksApartOnTheTableAndStartAboveIt) {
  for (auto make : {+[] { return Arm(); }, +[] { return Point(); }}) {
    std::unique_ptr<World> w = make();
    for (int seed = 0; seed < 200; ++seed) {
      w->Reset(seed);
      for (int d = 0; d < w->num_regions(); ++d) {
        EXPECT_DOUBLE_EQ(w->region(d).z(), 0.0);
        EXPECT_GE(w->region(d).x(), 0.5);
        EXPECT_LE(w->region(d).x(), 0.85);
        for (int e = 0; e < d; ++e) EXPECT_GE((w->region(d) - w->region(e)).norm(), 0.14);
      }
      EXPECT_GE(w->gripper().z(), 0.12) << w->name() << " seed " << seed;
    }
  }
}

TEST(World, TableTerminatesAndHorizonTruncates) {
  SceneSpec c = PaperScene(RobotSpec::Type::kPoint);
  c.robot.terminate_at_table = true;
  std::unique_ptr<World> p = MakeWorld(c);
  p->Reset(1);
  double down[3] = {0, 0, -0.5};
  StepResult r;
  int steps = 0;
  while (!(r = p->Step(down)).done()) ++steps;
  EXPECT_TRUE(r.terminated);
  EXPECT_LT(p->gripper().z(), 0.01);
  EXPECT_LT(steps, 30);
  p->Reset(1);
  double still[3] = {0, 0, 0};
  for (int t = 0; t < 99; ++t) ASSERT_FALSE(p->Step(still).done());
  r = p->Step(still);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  // By default the point rests on the table instead.
  std::unique_ptr<World> q = Point();
  q->Reset(1);
  for (int t = 0; t < 30; ++t) ASSERT_FALSE(q->Step(down).terminated);
  EXPECT_DOUBLE_EQ(q->gripper().z(), 0.0);
}

TEST(World, SaveRestoreRepeatsTheFuture) {
  std::unique_ptr<World> w = Arm();
  w->Reset(11);
  std::vector<double> a = {0.3, 0.2, -0.1, 0.4, 0.2, -0.3, 0.5};
  for (int t = 0; t < 3; ++t) w->Step(a.data());
  std::vector<double> saved = w->SaveState();
  for (int t = 0; t < 5; ++t) w->Step(a.data());
  std::vector<double> after = w->SaveState();
  w->RestoreState(saved);
  for (int t = 0; t < 5; ++t) w->Step(a.data());
  EXPECT_EQ(w->SaveState(), after);
}

}  // namespace
}  // namespace agrl::sim
