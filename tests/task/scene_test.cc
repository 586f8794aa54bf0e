// Scene files: the bad ones a user writes get exact, located messages; the
// paper's scene file is the paper's world; the observation layout of the
// paper's scene; a recorded scene reads back to the same world.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

#include "app/task/internal/yaml.h"
#include "app/task/io.h"
#include "app/task/scene_file.h"
#include "app/task/task.h"
#include "app/task/worlds.h"
#include "tests/support/run.h"

namespace agrl::task {
namespace {

namespace fs = std::filesystem;

std::string Src(const std::string& p) { return testing::SourceDir() + "/" + p; }

void Write(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

struct BadScene {
  const char* name;
  const char* yaml;
  const char* message;  // after "<file>"; DIR: the scene's directory
};

const BadScene kBad[] = {
    {"unknown_key", "regions:\n  - {name: red, at: [0.7, 0.1]}\nobstacles: []\n",
     ":3:1: error: unknown key 'obstacles' in the scene (expected one of: robot, table, regions, "
     "min_separation, control_hz, table_margin, camera)"},
    {"camera_own_view", "regions:\n  - {name: red, at: [0.7, 0.1]}\ncamera:\n  close: {fov: 20}\n",
     ":4:10: error: camera.close: a view of its own needs eye and target (or name one of iso, "
     "front, side, top to change that view)"},
    {"camera_name",
     "regions:\n  - {name: red, at: [0.7, 0.1]}\ncamera:\n  \"my view\": {eye: [1, 1, 1], target: "
     "[0, "
     "0, 0]}\n",
     ":4:3: error: camera: 'my view' is not a view name (letters, digits, _ and -, at most 40)"},
    {"camera_fov", "regions:\n  - {name: red, at: [0.7, 0.1]}\ncamera: {iso: {fov: 200}}\n",
     ":3:21: error: camera.iso.fov: 200 is out of range: expected more than 1 and up to 170 "
     "degrees"},
    {"no_regions", "table: {size: [1.2, 1.6]}\n",
     ":1:1: error: regions: expected a list of regions, e.g. - {name: red, shape: disk, at: [0.7, "
     "0.1]}"},
    {"bad_shape", "regions:\n  - {name: red, shape: cone, at: [0.7, 0.1]}\n",
     ":2:24: error: shape: expected disk, sphere or box, got 'cone'"},
    {"dup_name", "regions:\n  - {name: red, at: [0.7, 0.1]}\n  - {name: red, at: [0.6, 0.1]}\n",
     ":3:12: error: name: a second region named 'red'"},
    {"reserved", "regions:\n  - {name: gripper, at: [0.7, 0.1]}\n",
     ":2:12: error: name: 'gripper' is reserved (an operator, a constant or a robot feature)"},
    {"bad_name", "regions:\n  - {name: 2red, at: [0.7, 0.1]}\n",
     ":2:12: error: name: '2red' is not a plain name (letters, digits and _, not starting with a "
     "digit)"},
    {"box_no_size", "regions:\n  - {name: b, shape: box, at: [0.7, 0.1, 0.1]}\n",
     ":2:5: error: region 'b': a box needs size: [x, y, z] (m)"},
    {"neg_radius", "regions:\n  - {name: red, radius: -1, at: [0.7, 0.1]}\n",
     ":2:25: error: radius: expected a positive number, got -1"},
    {"at_and_sample",
     "regions:\n  - {name: red, at: [0.7, 0.1], sample: {x: [0.5, 0.6], y: [0, 0.1]}}\n",
     ":2:41: error: region 'red': give at or sample, not both"},
    {"neither", "regions:\n  - {name: red}\n",
     ":2:5: error: region 'red': needs at: [x, y] or sample: {x: [lo, hi], y: [lo, hi]}"},
    {"off_table", "regions:\n  - {name: red, at: [3.0, 0.1]}\n",
     ":2:21: error: region 'red': the disk must lie on the table (its centre within x [0.2, 1.3], "
     "y [-0.65, 0.85])"},
    {"bad_range", "regions:\n  - {name: red, sample: {x: [0.8, 0.5], y: [0, 0.1]}}\n",
     ":2:29: error: sample.x: expected [low, high] with low <= high, got [0.8, 0.5]"},
    {"bad_color", "regions:\n  - {name: red, color: \"#12345\", at: [0.7, 0.1]}\n",
     ":2:24: error: color: expected \"#rrggbb\" or [r, g, b] in [0, 1], got '#12345'"},
    {"color_range", "regions:\n  - {name: red, color: [2, 0, 0], at: [0.7, 0.1]}\n",
     ":2:25: error: color: expected components in [0, 1] (linear RGB), got 2"},
    {"bad_role", "regions:\n  - {name: red, role: enemy, at: [0.7, 0.1]}\n",
     ":2:23: error: role: expected target or obstacle, got 'enemy'"},
    {"missing_urdf", "robot: {urdf: nowhere.urdf}\nregions:\n  - {name: red, at: [0.7, 0.1]}\n",
     ":1:15: error: robot.urdf: DIR/nowhere.urdf does not exist"},
    {"point_with_tip",
     "robot: {type: point, tip: hand}\nregions:\n  - {name: red, at: [0.7, 0.1]}\n",
     ":1:27: error: robot.tip: the point robot has no tip (it takes max_speed, bounds, "
     "terminate_at_table)"},
    {"unreachable_point", "robot: {type: point}\nregions:\n  - {name: red, at: [0.2, 0.1]}\n",
     ":3:5: error: region 'red' lies outside the point robot's bounds: it cannot be reached"},
    {"nan_number", "min_separation: .nan\nregions:\n  - {name: red, at: [0.7, 0.1]}\n",
     ":1:17: error: min_separation: expected a number, got '.nan'"},
    {"bad_robot_type", "robot: {type: hexapod}\nregions:\n  - {name: red, at: [0.7, 0.1]}\n",
     ":1:15: error: robot.type: expected urdf or point, got 'hexapod'"},
    {"disk_z", "regions:\n  - {name: red, at: [0.7, 0.1, 0.2]}\n",
     ":2:21: error: at: a disk lies on the table (z = 0)"},
};

TEST(SceneFile, BadScenesHaveExactLocatedMessages) {
  std::string dir = testing::TempDir();
  for (const BadScene& b : kBad) {
    std::string scene = dir + "/" + b.name + ".yaml", task = dir + "/t_" + b.name + ".yaml";
    Write(scene, b.yaml);
    Write(task, std::string("scene: ") + b.name + ".yaml\nformula: F red\n");
    std::string want = scene + b.message;
    for (size_t at = want.find("DIR"); at != std::string::npos; at = want.find("DIR"))
      want.replace(at, 3, dir);
    try {
      LoadTaskWorld(task);
      ADD_FAILURE() << b.name << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), want) << b.name;
    }
  }
  fs::remove_all(dir);
}

// Regions the arm cannot reach (by IK: within the joint limits, not through
// the table) are refused when the world is made: a fixed one, and a sample
// box by its corners, with the closest approach.
TEST(SceneFile, RegionsBeyondTheArmsReach) {
  std::string dir = testing::TempDir();
  const std::string urdf = Src("assets/robots/baxter_arm/baxter_arm.urdf");
  Write(dir + "/far.yaml",
        "robot: {urdf: " + urdf + "}\nregions:\n  - {name: red, at: [1.3, 0.85]}\n");
  Write(dir + "/t.yaml", "scene: far.yaml\nformula: F red\n");
  Write(dir + "/box.yaml",
        "robot: {urdf: " + urdf +
            "}\nregions:\n  - {name: red, sample: {x: [1.25, 1.3], y: [0.8, 0.85]}}\n");
  Write(dir + "/u.yaml", "scene: box.yaml\nformula: F red\n");
  for (const auto& [task, want] : std::vector<std::pair<std::string, std::string>>{
           {"/t.yaml",
            "/far.yaml: error: region 'red' is out of reach: the tip comes no closer than 0.361 m "
            "to (1.3, 0.85, 0.02) (IK within the joint limits, clear of the table): move it "
            "closer"},
           {"/u.yaml",
            "/box.yaml: error: region 'red': its sample box's corner is out of reach: the tip "
            "comes no closer than 0.293 m to (1.25, 0.8, 0.02) (IK within the joint limits, clear "
            "of the table): shrink its sample box or move it closer"}}) {
    try {
      LoadTaskWorld(dir + task);
      ADD_FAILURE() << task << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), dir + want);
    }
  }
  fs::remove_all(dir);
}

TEST(SceneFile, UnknownJointAndTip) {
  std::string dir = testing::TempDir();
  const std::string urdf = Src("assets/robots/baxter_arm/baxter_arm.urdf");
  Write(dir + "/j.yaml", "robot: {urdf: " + urdf +
                             ", joints: [s0, elbow]}\nregions:\n  - {name: red, at: [0.7, 0.1]}\n");
  Write(dir + "/t.yaml", "scene: j.yaml\nformula: F red\n");
  try {
    LoadTaskWorld(dir + "/t.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir + "/j.yaml: error: robot.joints: 'elbow' is not a movable joint of " + urdf +
                  " (its movable joints: s0, s1, e0, e1, w0, w1, w2)");
  }
  Write(dir + "/k.yaml",
        "robot: {urdf: " + urdf + ", tip: claw}\nregions:\n  - {name: red, at: [0.7, 0.1]}\n");
  Write(dir + "/u.yaml", "scene: k.yaml\nformula: F red\n");
  try {
    LoadTaskWorld(dir + "/u.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/k.yaml: error: robot.tip: " + urdf +
                                         " has no link named 'claw'"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(TaskFile, StrictKeysTagsAndEpsilon) {
  std::string dir = testing::TempDir();
  auto error = [&](const std::string& text) {
    Write(dir + "/t.yaml", text);
    try {
      LoadTask(dir + "/t.yaml");
    } catch (const InputError& e) {
      return std::string(e.what()).substr(dir.size() + 7);  // after "<dir>/t.yaml"
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error("formula: F red\nregions: []\n"),
            ":2:1: error: unknown key 'regions' (expected one of: scene, env, horizon, epsilon, "
            "formula, predicates, "
            "shaped) (a scene's key: put it under scene:, or in a scene file that scene: names)");
  EXPECT_EQ(error("formula: !red U blue\n"),
            ":1:10: error: YAML read '!red' as a tag: a formula that starts with '!' must be "
            "quoted, e.g. formula: "
            "\"!red U blue\"");
  EXPECT_EQ(error("formula: F red\nepsilon: 0\n"),
            ":2:10: error: epsilon must be positive (m), got 0");
  EXPECT_EQ(error("formula: F red\nepsilon: .nan\n"),
            ":2:10: error: 'epsilon' must be a finite number, got '.nan'");
  EXPECT_EQ(error("formula: F red\nhorizon: 1e3x\n"),
            ":2:10: error: 'horizon' must be a finite number, got '1e3x'");
  fs::remove_all(dir);
}

// The paper's scene file is exactly the world the paper's code built: the
// same observation layout (16-D: 7 joints, then red, green, blue relative to
// the gripper) and the same states, seed for seed.
TEST(SceneFile, PaperSceneFileIsThePapersWorld) {
  sim::SceneSpec file = LoadSceneFile(Src("assets/scenes/paper.yaml"));
  auto a = WorldOf(file);
  auto b = MakeWorld("arm", 100);
  ASSERT_EQ(a->observation_size(), 16);
  std::vector<std::string> names = {"j0",      "j1",     "j2",     "j3",    "j4",      "j5",
                                    "j6",      "red_x",  "red_y",  "red_z", "green_x", "green_y",
                                    "green_z", "blue_x", "blue_y", "blue_z"};
  EXPECT_EQ(a->observation_names(), names);
  EXPECT_EQ(a->feature_names(), b->feature_names());
  for (uint64_t seed : {0u, 7u, 123u}) {
    a->Reset(seed);
    b->Reset(seed);
    EXPECT_EQ(a->SaveState(), b->SaveState()) << seed;
  }
  auto p = WorldOf(WithEnv(file, "point"));
  EXPECT_EQ(p->observation_size(), 12);
}

// A recorded scene (demo files, runs) reads back to the same world, and a
// changed robot file is an error that gives both hashes.
TEST(SceneFile, RecordedSceneRoundTripsAndChecksTheRobot) {
  std::string dir = testing::TempDir();
  for (const char* scene : {"assets/scenes/hazard.yaml", "assets/scenes/five_point.yaml"}) {
    sim::SceneSpec s = LoadSceneFile(Src(scene));
    std::string text = SceneYaml(s);
    sim::SceneSpec back = ParseScene(YAML::Load(text), "recorded", "/");
    std::string again = SceneYaml(back);
    EXPECT_EQ(again.substr(again.find('\n')), text.substr(text.find('\n'))) << scene;
    auto a = WorldOf(s), b = WorldOf(back);
    a->Reset(5);
    b->Reset(5);
    EXPECT_EQ(a->SaveState(), b->SaveState()) << scene;
  }
  fs::copy(Src("assets/robots"), dir + "/robots", fs::copy_options::recursive);
  Write(dir + "/s.yaml",
        "robot: {urdf: robots/baxter_arm/baxter_arm.urdf}\nregions:\n  - {name: red, at: [0.7, "
        "0.1]}\n");
  std::string text = SceneYaml(LoadSceneFile(dir + "/s.yaml"));
  std::string old_hash = FileHash(dir + "/robots/baxter_arm/baxter_arm.urdf");
  {
    std::ofstream(dir + "/robots/baxter_arm/baxter_arm.urdf", std::ios::app) << "<!-- edited -->\n";
  }
  try {
    ParseScene(YAML::Load(text), "demos.h5 (recorded scene)", "/");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    std::string m = e.what();
    EXPECT_NE(
        m.find("has changed since it was recorded (recorded hash " + old_hash +
               ", the file's now " + FileHash(dir + "/robots/baxter_arm/baxter_arm.urdf") + ")"),
        std::string::npos)
        << m;
  }
  fs::remove_all(dir);
}

// A recording names its files relative to where it is written: moved with
// the robot it names, it reads back as the same scene (and the same
// identity); an absolute path, as older recordings hold, still reads.
TEST(SceneFile, ARecordedSceneMovesWithItsFiles) {
  const std::string dir = testing::TempDir() + "scene_move";
  fs::remove_all(dir);
  fs::remove_all(dir + "_moved");
  fs::create_directories(dir + "/run");
  fs::copy(Src("assets/robots"), dir + "/robots", fs::copy_options::recursive);
  Write(dir + "/s.yaml",
        "robot: {urdf: robots/baxter_arm/baxter_arm.urdf}\nregions:\n  - {name: red, at: [0.7, "
        "0.1]}\n");
  const sim::SceneSpec s = LoadSceneFile(dir + "/s.yaml");
  const std::string text = SceneYaml(s, dir + "/run");
  EXPECT_NE(text.find("urdf: \"../robots/baxter_arm/baxter_arm.urdf\""), std::string::npos) << text;
  EXPECT_EQ(SceneYaml(s).find("urdf: \"../"), std::string::npos);
  EXPECT_EQ(SceneIdentity(text), SceneIdentity(SceneYaml(s)));
  fs::rename(dir, dir + "_moved");
  const sim::SceneSpec back = ParseScene(YAML::Load(text), "moved", dir + "_moved/run");
  EXPECT_EQ(back.robot.urdf, dir + "_moved/run/../robots/baxter_arm/baxter_arm.urdf");
  auto a = WorldOf(back), b = WorldOf(LoadSceneFile(dir + "_moved/s.yaml"));
  a->Reset(3);
  b->Reset(3);
  EXPECT_EQ(a->SaveState(), b->SaveState());
  EXPECT_THROW(ParseScene(YAML::Load(text), "moved", dir + "_moved"), InputError);
  fs::remove_all(dir + "_moved");
}

}  // namespace
}  // namespace agrl::task
