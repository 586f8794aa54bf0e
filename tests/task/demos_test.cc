// The demonstrator on both tasks, and the demos / rollout commands.

#include "app/task/demos.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "app/task/chooser.h"
#include "app/task/task.h"
#include "app/task/worlds.h"
#include "sim/demo_file.h"
#include "sim/demonstrator.h"
#include "tests/support/pty.h"
#include "tests/support/run.h"

namespace agrl::task {
namespace {

namespace fs = std::filesystem;
using testing::RunResult;

std::string Src(const std::string& p) { return testing::SourceDir() + "/" + p; }

// >= 98 % of scripted demonstrations satisfy the task (checked with fsa) on
// 50 seeds, for both tasks, on the arm and on the point world.
TEST(Demonstrator, SucceedsOnFiftySeeds) {
  for (const char* env : {"arm", "point"}) {
    std::unique_ptr<sim::World> world = MakeWorld(env, 100000);
    for (const char* task_file : {"assets/tasks/task1.yaml", "assets/tasks/task2.yaml"}) {
      Task task = LoadTask(Src(task_file), world->feature_names());
      fsa::Automaton a = fsa::Automaton::Build(task.formula());
      AutomatonChooser chooser(a, world->scene(), world->feature_names());
      int ok = 0;
      double seconds = 0;
      std::vector<int> first_disk(3, 0);
      for (int seed = 0; seed < 50; ++seed) {
        sim::Trajectory tr = sim::Demonstrate(*world, 100 + seed, chooser);
        bool sat = tr.finished && Satisfies(task.formula(), world->feature_names(), tr.features);
        ok += sat;
        seconds += tr.length() * world->control_period();
        // Which disk was reached first: the order of task 2 must vary.
        for (int t = 0; t < tr.features.rows(); ++t) {
          int hit = -1;
          for (int d = 0; d < 3; ++d)
            if (tr.features(t, world->name() == "arm" ? 7 + d : d) < 0.05) hit = d;
          if (hit >= 0) {
            ++first_disk[hit];
            break;
          }
        }
      }
      EXPECT_GE(ok, 49) << env << " " << task_file;
      EXPECT_NEAR(seconds / 50, 12.0, 1.5)
          << env << " " << task_file;  // about 12 s, as in the paper
      if (std::string(task_file).find("task1") != std::string::npos) {
        EXPECT_EQ(first_disk[0], 50) << env;  // always red first
      } else {
        for (int d = 0; d < 3; ++d) EXPECT_GE(first_disk[d], 5) << env << " disk " << d;
      }
    }
  }
}

// DiskOrder::kShortest visits task 2's disks in the order of the shortest
// tour (straight lines from the gripper's start through the disk centres),
// found here by trying all six orders; the order varies with the layout.
TEST(Demonstrator, ShortestOrderTakesTheShortestTour) {
  std::unique_ptr<sim::World> world = MakeWorld("point", 100000);
  const std::vector<std::string>& names = world->feature_names();
  auto index = [&](const std::string& n) {
    return static_cast<int>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  Task task = LoadTask(Src("assets/tasks/task2.yaml"), names);
  fsa::Automaton a = fsa::Automaton::Build(task.formula());
  AutomatonChooser chooser(a, world->scene(), names, DiskOrder::kShortest);
  sim::DemonstratorConfig dc;
  dc.feedback = true;
  int shortest = 0, satisfied = 0;
  std::set<std::vector<int>> orders;
  for (int seed = 0; seed < 30; ++seed) {
    sim::Trajectory tr = sim::Demonstrate(*world, 500 + seed, chooser, dc);
    satisfied += tr.finished && Satisfies(task.formula(), names, tr.features);
    std::vector<int> visited;
    for (int t = 0; t < tr.features.rows(); ++t)
      for (int d = 0; d < 3; ++d)
        if (tr.features(t, index("dist_" + world->scene().regions[d].name)) < 0.05 &&
            std::find(visited.begin(), visited.end(), d) == visited.end())
          visited.push_back(d);
    // Disk centres relative to the gripper's start.
    std::vector<Eigen::Vector3d> disk(3);
    for (int d = 0; d < 3; ++d)
      for (int k = 0; k < 3; ++k)
        disk[d][k] = tr.features(0, index(world->scene().regions[d].name + "_x") + k);
    std::vector<int> order = {0, 1, 2}, best;
    double best_length = 1e9;
    do {
      double length = disk[order[0]].norm() + (disk[order[1]] - disk[order[0]]).norm() +
                      (disk[order[2]] - disk[order[1]]).norm();
      if (length < best_length) best_length = length, best = order;
    } while (std::next_permutation(order.begin(), order.end()));
    shortest += visited == best;
    orders.insert(visited);
  }
  EXPECT_GE(satisfied, 29);
  EXPECT_GE(shortest, 28);  // passing through a disk on the way may visit it early
  EXPECT_GE(orders.size(), 3u);
}

// Feedback demonstrations with a minimum approach speed never slow below
// it (times the demo's speed factor, at least 1 - speed_variation) until
// the task is done, and still satisfy it.
TEST(Demonstrator, FeedbackKeepsTheMinimumSpeed) {
  std::unique_ptr<sim::World> world = MakeWorld("point", 100000);
  Task task = LoadTask(Src("assets/tasks/task1.yaml"), world->feature_names());
  fsa::Automaton a = fsa::Automaton::Build(task.formula());
  AutomatonChooser chooser(a, world->scene(), world->feature_names(), DiskOrder::kFixed);
  sim::DemonstratorConfig dc;
  dc.feedback = true;
  dc.noise = 0;
  dc.cruise_speed = 0.9;
  dc.min_speed = 0.3;
  for (int seed = 0; seed < 10; ++seed) {
    sim::Trajectory tr = sim::Demonstrate(*world, 700 + seed, chooser, dc);
    EXPECT_TRUE(tr.finished && Satisfies(task.formula(), world->feature_names(), tr.features))
        << seed;
    double slowest = 1e9;
    for (int t = 0; t < tr.actions.rows(); ++t)
      slowest = std::min(slowest, tr.actions.row(t).norm());
    EXPECT_GE(slowest, 0.3 * (1 - dc.speed_variation) - 1e-9) << seed;
  }
}

class DemoCli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::TempDir(); }
  void TearDown() override { fs::remove_all(dir_); }
  RunResult Agrl(std::vector<std::string> args) {
    args.insert(args.begin(), testing::AgrlBinary());
    return testing::Run(args);
  }
  std::string Write(const std::string& name, const std::string& content) {
    std::string p = dir_ + "/" + name;
    std::ofstream(p) << content;
    return p;
  }
  static std::string Slurp(const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  std::string dir_;
};

TEST_F(DemoCli, GenerateInfoAndRoundTrip) {
  std::string out = dir_ + "/d.h5";
  RunResult r = Agrl({"demos", "generate", "--task", Src("assets/tasks/task2.yaml"), "--n", "3",
                      "--out", out, "--seed", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 3 demonstrations of F red & F green & F blue (arm"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("dropped 0 of 3"), std::string::npos) << r.out;
  r = Agrl({"demos", "info", out, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"demos\": 3, \"satisfied\": 3, \"lengths\": [", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\"formula\": \"F red & F green & F blue\"}"), std::string::npos) << r.out;
  sim::DemoFile f = sim::ReadDemoFile(out);
  ASSERT_EQ(f.demos.size(), 3u);
  const sim::DemoRecord& d = f.demos[0];
  EXPECT_EQ(d.q[0], 0);
  EXPECT_EQ(d.q[d.length()], 7);  // qf of task 2's eight states
  EXPECT_EQ(d.observations.cols(), 16);
  r = Agrl({"demos", "info", Write("bad.h5", "not hdf5")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, dir_ + "/bad.h5: error: not an HDF5 file\n");
  r = Agrl(
      {"demos", "generate", "--task", Src("assets/tasks/task1.yaml"), "--out", dir_ + "/no/d.h5"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos);
}

TEST_F(DemoCli, ImportCsv) {
  std::string task = Src("assets/tasks/task1.yaml");
  std::string header =
      "demo,x,y,z,red_x,red_y,red_z,green_x,green_y,green_z,blue_x,blue_y,blue_z,a0,a1,a2\n";
  std::string disks = "0.6,0,0,0.7,0.2,0,0.8,-0.1,0";
  std::string csv =
      Write("d.csv", header + "0,0.6,0,0.3," + disks + ",0,0,-0.5\n" + "0,0.6,0,0.02," + disks +
                         ",0.5,0.5,0\n" + "0,0.7,0.2,0.02," + disks + ",0.5,-0.5,0\n" +
                         "0,0.8,-0.1,0.02," + disks + ",0,0,0\n" + "1,0.5,0.3,0.3," + disks +
                         ",0,0,0\n" + "1,0.5,0.3,0.31," + disks + ",0,0,0\n");
  std::string out = dir_ + "/i.h5";
  RunResult r = Agrl({"demos", "import", csv, "--task", task, "--env", "point", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            "imported 2 demonstrations (1 satisfy F (red & F (green & F blue))) to " + out + "\n");
  sim::DemoFile f = sim::ReadDemoFile(out);
  ASSERT_EQ(f.demos.size(), 2u);
  EXPECT_EQ(f.demos[0].length(), 3);
  EXPECT_DOUBLE_EQ(f.demos[0].actions(0, 2), -0.5);
  std::string bad = Write("b.csv", header + "0,0.6,0,0.3," + disks + ",0,0\n");
  r = Agrl({"demos", "import", bad, "--task", task, "--env", "point", "--out", dir_ + "/b.h5"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, bad + ":2: error: expected 16 fields (one per header name), found 15\n");
  EXPECT_FALSE(fs::exists(dir_ + "/b.h5"));
  std::string wrong = Write("w.csv", "demo,x,y\n0,1,2\n");
  r = Agrl({"demos", "import", wrong, "--task", task, "--env", "point", "--out", dir_ + "/w.h5"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(wrong + ":1: error: header is 'demo,x,y', expected 'demo,x,y,z,red_x"),
            std::string::npos)
      << r.err;
}

TEST_F(DemoCli, RolloutIsDeterministic) {
  std::string task = Src("assets/tasks/task1.yaml");
  for (const char* env : {"arm", "point"}) {
    std::string a = dir_ + "/a.csv", b = dir_ + "/b.csv", c = dir_ + "/c.csv";
    ASSERT_EQ(Agrl({"rollout", "--task", task, "--env", env, "--policy", "random", "--seed", "4",
                    "--csv", a})
                  .exit_code,
              0);
    ASSERT_EQ(Agrl({"rollout", "--task", task, "--env", env, "--policy", "random", "--seed", "4",
                    "--csv", b})
                  .exit_code,
              0);
    ASSERT_EQ(Agrl({"rollout", "--task", task, "--env", env, "--policy", "random", "--seed", "5",
                    "--csv", c})
                  .exit_code,
              0);
    EXPECT_EQ(Slurp(a), Slurp(b)) << env;
    EXPECT_NE(Slurp(a), Slurp(c)) << env;
    EXPECT_EQ(Slurp(a).rfind("step,", 0), 0u);
    EXPECT_NE(Slurp(a).find(",q\n"), std::string::npos);
  }
  RunResult r = Agrl({"rollout", "--task", task, "--policy", "clever", "--csv", dir_ + "/x.csv"});
  EXPECT_EQ(r.exit_code, 2);
}

// `demos generate --preset` writes the demonstrations a training run
// generates for itself (its demos.h5), value for value: the preset's
// demo_* options and count, the run's seed and --config.
TEST_F(DemoCli, GenerateWithAPresetWritesTheRunsDemonstrations) {
  std::string task = Src("assets/tasks/task2.yaml");
  std::string cfg = Write("short.yaml",
                          "bc_updates: 20\ncritic_warmup: 0\neval_every: 1000\neval_episodes: "
                          "1\nnum_demos: 4\ndemo_speed: 0.4\n");
  RunResult run = Agrl({"train", "--task", task, "--env", "point", "--seed", "3", "--steps", "1000",
                        "--config", cfg, "--out", dir_ + "/run"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  RunResult gen = Agrl({"demos", "generate", "--task", task, "--env", "point", "--preset", "fast",
                        "--seed", "3", "--config", cfg, "--out", dir_ + "/gen.h5"});
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  EXPECT_NE(gen.out.find("wrote 4 demonstrations"), std::string::npos) << gen.out;
  EXPECT_NE(gen.out.find("as agrl train --preset fast --seed 3 --config " + cfg), std::string::npos)
      << gen.out;
  sim::DemoFile a = sim::ReadDemoFile(dir_ + "/run/demos.h5");
  sim::DemoFile b = sim::ReadDemoFile(dir_ + "/gen.h5");
  EXPECT_EQ(a.formula, b.formula);
  EXPECT_EQ(a.env_args, b.env_args);
  EXPECT_EQ(a.scene, b.scene);
  EXPECT_EQ(a.feature_names, b.feature_names);
  ASSERT_EQ(a.demos.size(), 4u);
  ASSERT_EQ(b.demos.size(), a.demos.size());
  for (size_t i = 0; i < a.demos.size(); ++i) {
    EXPECT_EQ(a.demos[i].observations, b.demos[i].observations) << i;
    EXPECT_EQ(a.demos[i].actions, b.demos[i].actions) << i;
    EXPECT_EQ(a.demos[i].states, b.demos[i].states) << i;
    EXPECT_EQ(a.demos[i].q, b.demos[i].q) << i;
  }
  // Another seed or speed: other demonstrations.
  gen = Agrl({"demos", "generate", "--task", task, "--env", "point", "--preset", "fast", "--seed",
              "3", "--n", "4", "--out", dir_ + "/fast.h5"});
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  EXPECT_NE(sim::ReadDemoFile(dir_ + "/fast.h5").demos[0].actions, a.demos[0].actions);
  // The paper's style, 12 s timed plans, is another thing again; --config
  // means nothing without a preset.
  gen = Agrl({"demos", "generate", "--task", task, "--env", "point", "--seed", "3", "--n", "4",
              "--config", cfg, "--out", dir_ + "/timed.h5"});
  EXPECT_EQ(gen.exit_code, 2);
  EXPECT_NE(gen.err.find("give --preset too"), std::string::npos) << gen.err;
  EXPECT_FALSE(fs::exists(dir_ + "/timed.h5"));
  gen = Agrl(
      {"demos", "generate", "--task", task, "--preset", "fastest", "--out", dir_ + "/none.h5"});
  EXPECT_EQ(gen.exit_code, 2);
  EXPECT_NE(gen.err.find("fastest"), std::string::npos) << gen.err;
  EXPECT_FALSE(fs::exists(dir_ + "/none.h5"));
}

TEST_F(DemoCli, TaskFileErrorsAreLocated) {
  std::string t = Write(
      "t.yaml", "env: arm\nformula: F (red & F purple)\npredicates:\n  red: \"dist_red < 0.05\"\n");
  RunResult r = Agrl({"rollout", "--task", t, "--csv", dir_ + "/x.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(
      r.err,
      t + ":2:21: error: unknown predicate 'purple' (defined: red green blue)\nF (red & F purple)\n"
          "           ^~~~~~\n");
  std::string e =
      Write("e.yaml", "env: moon\nformula: F red\npredicates:\n  red: \"dist_red < 0.05\"\n");
  r = Agrl({"rollout", "--task", e, "--csv", dir_ + "/x.csv"});
  EXPECT_EQ(r.err, e + ":1:6: error: env is 'moon', expected arm or point\n");
  std::string f = Write("f.yaml", "formula: F red\npredicates:\n  red: \"dist_rd < 0.05\"\n");
  r = Agrl({"rollout", "--task", f, "--csv", dir_ + "/x.csv"});
  EXPECT_NE(r.err.find(f + ":3:9: error: unknown feature 'dist_rd'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace agrl::task

namespace agrl::task {
namespace {

TEST(ProgressSteps, VisitsATaskAsksFor) {
  auto steps = [](const std::string& f) {
    fsa::ParseOptions o;
    o.free_atoms = true;
    return ProgressSteps(fsa::Automaton::Build(fsa::Parse(f, o).formula));
  };
  EXPECT_EQ(steps("F (red & F (green & F blue))"), 3);
  EXPECT_EQ(steps("F red & F green & F blue"), 3);
  EXPECT_EQ(steps("F (red & F (green & F (blue & F yellow)))"), 4);
  EXPECT_EQ(steps("!hazard U (red & (!hazard U green))"), 2);
  EXPECT_EQ(steps("F orb & F crate & F (red & F green & F blue)"), 5);
}

// A scene without `home` gets one solved from the robot, and the
// demonstrator succeeds from it: Baxter and the UR5 (their shipped scenes
// with home and start_spread taken out) and a small 5-joint desktop arm on
// a small table that no scene was ever tuned for.
TEST(Demonstrator, SolvedHomesGiveSatisfyingDemonstrations) {
  const std::string dir = testing::TempDir() + "/solved";
  fs::create_directories(dir);
  auto strip = [&](const std::string& scene, const std::string& out) {
    std::ifstream in(Src("assets/scenes/" + scene));
    std::ofstream o(dir + "/" + out);
    for (std::string line; std::getline(in, line);) {
      if (line.find("home:") != std::string::npos ||
          line.find("start_spread:") != std::string::npos)
        continue;
      size_t r = line.find("../robots/");
      if (r != std::string::npos) line.replace(r, 10, Src("assets/robots/"));
      o << line << "\n";
    }
  };
  strip("paper.yaml", "baxter.yaml");
  strip("ur5.yaml", "ur5.yaml");
  std::ofstream(dir + "/desk.yaml")
      << "robot: {urdf: " << Src("assets/robots/desk5_arm/desk5_arm.urdf") << ", tip: tool_tip}\n"
      << "table: {size: [0.6, 0.6], center: [0.2, 0.0]}\nregions:\n"
      << "  - {name: red, radius: 0.025, sample: {x: [0.15, 0.3], y: [-0.15, 0.15]}}\n"
      << "  - {name: green, radius: 0.025, sample: {x: [0.15, 0.3], y: [-0.15, 0.15]}}\n"
      << "  - {name: blue, radius: 0.025, sample: {x: [0.15, 0.3], y: [-0.15, 0.15]}}\n"
      << "min_separation: 0.07\n";
  for (const char* scene : {"baxter", "ur5", "desk"}) {
    std::ofstream(dir + "/" + scene + "_task.yaml")
        << "scene: " << scene << ".yaml\nformula: F (red & F (green & F blue))\n";
    TaskWorld tw = LoadTaskWorld(dir + "/" + scene + "_task.yaml");
    tw.world->Reset(0);
    ASSERT_FALSE(tw.world->home().empty()) << scene;
    // The home is inside the limits and the tip is above the regions' middle.
    EXPECT_GT(tw.world->gripper().z(), 0.1) << scene;
    fsa::Automaton a = fsa::Automaton::Build(tw.task.formula());
    DemoGeneration g;
    g.n = 20;
    g.max_attempts = 20;
    g.config.feedback = true;  // training's style
    g.config.cruise_speed = 0.3;
    int dropped = 0;
    sim::SceneSpec long_scene = tw.task.scene;
    long_scene.horizon = 100000;
    std::unique_ptr<sim::World> w = WorldOf(long_scene);
    sim::DemoFile f = GenerateDemos(tw.task, *w, a, g, &dropped);
    EXPECT_GE(f.demos.size(), 19u) << scene << ": " << dropped << " dropped";
  }
  fs::remove_all(dir);
}

// When demonstrations fail, the message names the region they were heading
// for, how close the tip came, what stopped them and what to change: a
// 1 cm disk that the gripper hovering 2.2 cm over its centre never enters.
TEST(DemosCommand, TheFailureMessageSaysWhyPerRegion) {
  const std::string dir = testing::TempDir() + "/why";
  fs::create_directories(dir);
  std::ofstream(dir + "/s.yaml")
      << "robot: {urdf: " << Src("assets/robots/ur5_arm/ur5_arm.urdf")
      << ", tip: tool_tip, base: {xyz: [0.2, 0.1, 0]}}\nregions:\n"
      << "  - {name: red, radius: 0.05, sample: {x: [0.5, 0.6], y: [-0.1, 0.1]}}\n"
      << "  - {name: dot, radius: 0.01, sample: {x: [0.5, 0.6], y: [0.2, 0.3]}}\n";
  std::ofstream(dir + "/t.yaml") << "scene: s.yaml\nformula: F (red & F dot)\n";
  RunResult r = testing::Run({testing::AgrlBinary(), "demos", "generate", "--task", dir + "/t.yaml",
                              "--n", "2", "--out", dir + "/d.h5"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("only 0 of 14 demonstrations satisfied"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("what stopped the 14 that failed:\n  dot: 14 stopped on the way to it, "
                       "closest approach 0.0"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("timed out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("what to change:\n  - robot.tip_offset: the tip ends within"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir + "/d.h5"));
  fs::remove_all(dir);
}

// Generating demonstrations shows a progress line on a terminal (k of n,
// what was tried, an ETA), and nothing of it in a pipe.
TEST(DemosCommand, ProgressOnATerminalNotInAPipe) {
  const std::string dir = testing::TempDir() + "/progress";
  fs::create_directories(dir);
  const std::vector<std::string> args = {testing::AgrlBinary(),
                                         "demos",
                                         "generate",
                                         "--task",
                                         Src("assets/tasks/task1.yaml"),
                                         "--env",
                                         "point",
                                         "--n",
                                         "30",
                                         "--out",
                                         dir + "/d.h5"};
  {
    testing::PtyProcess p(args, 120, 40);
    ASSERT_TRUE(p.WaitFor("wrote 30 demonstrations", 60)) << p.output();
    EXPECT_EQ(p.Wait(), 0);
    EXPECT_NE(p.output().find("] 30/30 demonstrations  tried 30, 0 failed  ETA"), std::string::npos)
        << p.output();
    EXPECT_NE(p.output().find("\r\033[K"), std::string::npos);  // cleared before the summary
  }
  fs::remove(dir + "/d.h5");
  RunResult r = testing::Run(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("demonstrations  tried"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace agrl::task
