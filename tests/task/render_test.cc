// Offscreen rendering and the media pipeline: golden images, properties,
// video files and bad input. Run with GALLIUM_DRIVER=llvmpipe (ctest sets it).

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "app/task/recording.h"
#include "app/task/scene_file.h"
#include "app/task/task.h"
#include "app/task/worlds.h"
#include "fsa/parse.h"
#include "media/media.h"
#include "tests/support/image_compare.h"
#include "tests/support/run.h"

namespace agrl {
namespace {

namespace fs = std::filesystem;

struct Arm {
  std::unique_ptr<sim::World> world = task::MakeWorld("arm", 100);
  task::Task task =
      task::LoadTask(testing::SourceDir() + "/assets/tasks/task1.yaml", world->feature_names());
  fsa::Automaton automaton = fsa::Automaton::Build(task.formula());
};

media::RecorderOptions Small() {
  media::RecorderOptions o;
  o.width = 160;
  o.height = 120;
  return o;
}

// llvmpipe gives the same bytes for the same scene; the thresholds leave room
// for another Mesa/LLVM version's rounding: max 48 (a few edge pixels of an
// antialiased silhouette may move by one sample), mean 1.0 (no shift of a
// surface's shade).
TEST(Render, GoldenWorldView) {
  Arm arm;
  arm.world->Reset(3);
  media::Recorder rec(*arm.world, arm.automaton, Small());
  render::Image view = rec.View(*arm.world);
  EXPECT_EQ(view.width, 160);
  EXPECT_EQ(view.height, 120);
  std::string msg = testing::CompareWithGolden(view, "arm_seed3_160x120.png", 48, 1.0);
  EXPECT_TRUE(msg.empty()) << msg;
}

// A whole annotated frame: the thresholds are looser for text (freetype
// hinting can differ by version): max 96, mean 1.5.
TEST(Render, GoldenOverlayFrame) {
  Arm arm;
  arm.world->Reset(3);
  media::Recorder rec(*arm.world, arm.automaton, media::RecorderOptions{});
  std::vector<double> f(arm.world->feature_names().size());
  arm.world->Features(f.data());
  Eigen::MatrixXd feats = Eigen::Map<Eigen::MatrixXd>(f.data(), 1, static_cast<long>(f.size()));
  media::StepInfo info = task::AnnotateEpisode(arm.automaton, arm.task.formula(),
                                               arm.world->feature_names(), feats)[0];
  info.caption = "golden frame";
  render::Image frame = rec.Compose(*arm.world, info);
  EXPECT_EQ(frame.width, 960);
  std::string msg = testing::CompareWithGolden(frame, "overlay_seed3_960x480.png", 96, 1.5);
  EXPECT_TRUE(msg.empty()) << msg;
}

// A golden view of every shipped scene beyond the paper's: regions in their
// shapes and colours (flat disks, outlined targets in the air, a solid
// obstacle with a dark frame) and each robot in its materials.
TEST(Render, GoldenSceneViews) {
  for (const char* name : {"four_disks", "avoid_hazard", "point_five", "ur5_task1"}) {
    task::TaskWorld tw =
        task::LoadTaskWorld(testing::SourceDir() + "/assets/tasks/" + name + ".yaml");
    fsa::Automaton a = fsa::Automaton::Build(tw.task.formula());
    tw.world->Reset(3);
    media::RecorderOptions o;
    o.width = 320;
    o.height = 240;
    media::Recorder rec(*tw.world, a, o);
    render::Image view = rec.View(*tw.world);
    std::string msg = testing::CompareWithGolden(
        view, std::string("scene_") + name + "_seed3_320x240.png", 48, 1.0);
    EXPECT_TRUE(msg.empty()) << name << ": " << msg;
  }
}

// The paper's scene keeps the presets exactly (its golden frames stay):
// its FrameBox is the one they are drawn for.
TEST(Camera, ThePaperSceneKeepsThePresets) {
  Arm arm;
  Eigen::Vector3d lo, hi;
  media::FrameBox(*arm.world, &lo, &hi);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(lo[k], media::kPaperFrameLo[k], 1e-9);
    EXPECT_NEAR(hi[k], media::kPaperFrameHi[k], 1e-9);
  }
  for (const std::string& name : media::CameraNames()) {
    render::Camera a = media::NamedCamera(name), b = media::SceneCamera(name, *arm.world);
    EXPECT_EQ(a.eye, b.eye) << name;
    EXPECT_EQ(a.target, b.target) << name;
    EXPECT_EQ(a.fov_y_degrees, b.fov_y_degrees) << name;
  }
}

// The projected bounding box of `points` (each point's pixel) lies in the frame.
void ExpectInFrame(const render::Camera& c, const std::vector<Eigen::Vector3d>& points,
                   const std::string& what) {
  Eigen::Vector2f lo(1e9f, 1e9f), hi(-1e9f, -1e9f);
  for (const auto& p : points) {
    Eigen::Vector2f px = render::ProjectToPixel(c, 640, 480, p.cast<float>());
    ASSERT_TRUE(std::isfinite(px.x()) && std::isfinite(px.y())) << what << ": behind the camera";
    lo = lo.cwiseMin(px), hi = hi.cwiseMax(px);
  }
  EXPECT_TRUE(lo.x() >= 0 && lo.y() >= 0 && hi.x() <= 640 && hi.y() <= 480)
      << what << ": pixels (" << lo.transpose() << ") to (" << hi.transpose() << ")";
}

// For every shipped scene (and a small desktop arm's, with no home and no
// camera given) and every named view: the robot's projected bounding box
// (at home) and every region's (its whole sample box) lie in the frame.
TEST(Camera, EveryShippedSceneIsInFrame) {
  std::vector<std::string> tasks;
  for (const auto& e : fs::directory_iterator(testing::SourceDir() + "/assets/tasks"))
    tasks.push_back(e.path().string());
  std::sort(tasks.begin(), tasks.end());
  const std::string dir = testing::TempDir() + "/desk";
  fs::create_directories(dir);
  std::ofstream(dir + "/desk.yaml")
      << "robot: {urdf: " << testing::SourceDir()
      << "/assets/robots/desk5_arm/desk5_arm.urdf, tip: tool_tip}\n"
      << "table: {size: [0.6, 0.6], center: [0.2, 0.0]}\nregions:\n"
      << "  - {name: red, radius: 0.025, sample: {x: [0.15, 0.3], y: [-0.15, 0.15]}}\n"
      << "  - {name: blue, radius: 0.025, sample: {x: [0.15, 0.3], y: [-0.15, 0.15]}}\n"
      << "min_separation: 0.07\n";
  std::ofstream(dir + "/t.yaml") << "scene: desk.yaml\nformula: F (red & F blue)\n";
  tasks.push_back(dir + "/t.yaml");
  for (const std::string& task : tasks) {
    task::TaskWorld tw = task::LoadTaskWorld(task);
    const sim::World& w = *tw.world;
    std::vector<Eigen::Vector3d> robot;
    if (const sim::RobotModel* m = w.model()) {
      std::vector<double> q;
      w.Configuration(&q);
      for (size_t k = 0; k < w.actuated_dofs().size(); ++k)
        q[static_cast<size_t>(w.actuated_dofs()[k])] = w.home()[k];
      std::vector<Eigen::Isometry3d> poses;
      sim::ForwardKinematics(*m, q.data(), w.base(), &poses);
      for (size_t l = 0; l < m->links.size(); ++l)
        for (const sim::Visual& v : m->links[l].visuals)
          for (const Eigen::Vector3f& p : v.shape.mesh.positions)
            robot.push_back(poses[l] * (v.shape.origin * p.cast<double>()));
    } else {
      robot.push_back(w.scene().robot.lower);
      robot.push_back(w.scene().robot.upper);
    }
    for (const std::string& name : media::CameraNames()) {
      render::Camera c = media::SceneCamera(name, w);
      const std::string what = fs::path(task).filename().string() + " " + name;
      ExpectInFrame(c, robot, what + ", the robot");
      for (const sim::RegionSpec& r : w.scene().regions) {
        const double e = r.BoundingRadius();
        const Eigen::Vector3d a = r.sampled ? r.sample_lo : r.at,
                              b = r.sampled ? r.sample_hi : r.at;
        const Eigen::Vector3d ext(e, e, r.shape == sim::RegionShape::kDisk ? 0.0 : e);
        const Eigen::Vector3d l = a - ext, h = b + ext;
        std::vector<Eigen::Vector3d> corners;
        for (int k = 0; k < 8; ++k)
          corners.push_back(
              Eigen::Vector3d((k & 1 ? h : l).x(), (k & 2 ? h : l).y(), (k & 4 ? h : l).z()));
        ExpectInFrame(c, corners, what + ", region " + r.name);
      }
    }
  }
  fs::remove_all(dir);
}

// A scene's camera: entry changes a preset (what it gives) or adds a view.
TEST(Camera, AScenesCameraEntryOverridesOrAddsAView) {
  const std::string dir = testing::TempDir() + "/cam";
  fs::create_directories(dir);
  std::ofstream(dir + "/s.yaml")
      << "robot: {urdf: " << testing::SourceDir()
      << "/assets/robots/ur5_arm/ur5_arm.urdf, tip: tool_tip, "
      << "base: {xyz: [0.2, 0.1, 0]}}\nregions:\n  - {name: red, at: [0.6, 0.1]}\n"
      << "camera:\n  iso: {fov: 30}\n  close: {eye: [1.2, -0.6, 0.7], target: [0.6, 0.1, 0.1]}\n";
  std::ofstream(dir + "/t.yaml") << "scene: s.yaml\nformula: F red\n";
  task::TaskWorld tw = task::LoadTaskWorld(dir + "/t.yaml");
  render::Camera iso = media::SceneCamera("iso", *tw.world);
  EXPECT_EQ(iso.fov_y_degrees, 30.0f);
  EXPECT_NE(iso.eye, media::NamedCamera("iso").eye);  // framed for this scene
  render::Camera close = media::SceneCamera("close", *tw.world);
  EXPECT_EQ(close.eye, Eigen::Vector3f(1.2f, -0.6f, 0.7f));
  EXPECT_EQ(close.target, Eigen::Vector3f(0.6f, 0.1f, 0.1f));
  try {
    media::SceneCamera("far", *tw.world);
    ADD_FAILURE() << "accepted";
  } catch (const media::MediaError& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown camera 'far' (expected one of: iso, front, side, top, close)");
  }
  // Written into a recorded scene and read back; not part of its identity.
  const std::string yaml = task::SceneYaml(tw.task.scene);
  EXPECT_NE(yaml.find("camera:\n  iso: {fov: 30}\n  close: {eye: [1.2"), std::string::npos) << yaml;
  EXPECT_EQ(task::SceneIdentity(yaml).find("camera"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Render, DeterministicAndNotBlank) {
  Arm arm;
  arm.world->Reset(5);
  media::RecorderOptions o;
  o.width = 320;
  o.height = 240;
  media::Recorder rec(*arm.world, arm.automaton, o);
  render::Image a = rec.View(*arm.world), b = rec.View(*arm.world);
  EXPECT_EQ(a.rgb, b.rgb);
  // Not blank: many distinct colours, and the three disks' hues are present.
  int reddish = 0, greenish = 0, blueish = 0;
  for (size_t i = 0; i < a.rgb.size(); i += 3) {
    int r = a.rgb[i], g = a.rgb[i + 1], bl = a.rgb[i + 2];
    reddish += r > g + 80 && r > bl + 80;
    greenish += g > r + 80 && g > bl + 80;
    blueish += bl > r + 80 && bl > g + 60;
  }
  EXPECT_GT(reddish, 5);
  EXPECT_GT(greenish, 5);
  EXPECT_GT(blueish, 5);
}

TEST(Render, MovingADiskChangesOnlyPixelsNearIt) {
  Arm arm;
  arm.world->Reset(7);
  media::RecorderOptions o;
  o.width = 320;
  o.height = 240;
  media::Recorder rec(*arm.world, arm.automaton, o);
  render::Image before = rec.View(*arm.world);
  std::vector<double> s = arm.world->SaveState();
  Eigen::Vector3d old_disk = arm.world->region(0);
  s[14] += 0.04;  // red disk x += 4 cm
  arm.world->RestoreState(s);
  render::Image after = rec.View(*arm.world);
  render::Camera cam = media::NamedCamera("iso");
  Eigen::Vector2f p0 =
      render::ProjectToPixel(cam, after.width, after.height, old_disk.cast<float>());
  Eigen::Vector2f p1 =
      render::ProjectToPixel(cam, after.width, after.height, arm.world->region(0).cast<float>());
  int changed = 0, far = 0;
  for (int y = 0; y < after.height; ++y)
    for (int x = 0; x < after.width; ++x) {
      bool diff = false;
      for (int c = 0; c < 3; ++c)
        diff = diff || before.row(y)[3 * x + c] != after.row(y)[3 * x + c];
      if (!diff) continue;
      ++changed;
      float d = std::min((Eigen::Vector2f(x, y) - p0).norm(), (Eigen::Vector2f(x, y) - p1).norm());
      if (d > 30) ++far;  // the disk is ~20 px across here
    }
  EXPECT_GT(changed, 20);
  EXPECT_EQ(far, 0);
}

TEST(Render, HighlightedStateFollowsQ) {
  Arm arm;
  render::Image q0 = media::AutomatonImage(arm.automaton, 320, 180, 0);
  render::Image q1 = media::AutomatonImage(arm.automaton, 320, 180, 1);
  render::Image q1b = media::AutomatonImage(arm.automaton, 320, 180, 1);
  EXPECT_NE(q0.rgb, q1.rgb);
  EXPECT_EQ(q1.rgb, q1b.rgb);
  // The fill colour appears in both, in different places.
  auto yellow = [](const render::Image& im) {
    long sx = 0, n = 0;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) {
        const uint8_t* p = im.row(y) + 3 * x;
        if (p[0] > 230 && p[1] > 180 && p[1] < 220 && p[2] < 100) sx += x, ++n;
      }
    return n > 0 ? sx / n : -1;
  };
  EXPECT_GT(yellow(q0), 0);
  EXPECT_GT(yellow(q1), yellow(q0));  // q1 is right of q0 in the layout
}

// 256 states and 6,561 edges: graphviz would take about a minute and draw an
// unreadable picture. The panel lists the current state and its guards
// instead: no filled node, and the list follows q.
TEST(Render, LargeAutomatonIsListedNotLaidOut) {
  fsa::ParseOptions o;
  o.free_atoms = true;
  fsa::ParseResult r = fsa::Parse("F a0 & F a1 & F a2 & F a3 & F a4 & F a5 & F a6 & F a7", o);
  ASSERT_TRUE(r.ok());
  fsa::Automaton a = fsa::Automaton::Build(r.formula);
  ASSERT_EQ(a.states().size(), 256u);
  render::Image q0 = media::AutomatonImage(a, 640, 360, 0);
  render::Image q1 = media::AutomatonImage(a, 640, 360, 1);
  EXPECT_NE(q0.rgb, q1.rgb);
  long filled = 0, ink = 0;
  for (int y = 0; y < q0.height; ++y)
    for (int x = 0; x < q0.width; ++x) {
      const uint8_t* p = q0.row(y) + 3 * x;
      if (p[0] > 230 && p[1] > 180 && p[1] < 220 && p[2] < 100) ++filled;
      if (p[0] < 128) ++ink;
    }
  EXPECT_EQ(filled, 0);
  EXPECT_GT(ink, 500);  // the guards out of q0 are written
}

TEST(Render, BadInput) {
  EXPECT_THROW(media::NamedCamera("fisheye"), media::MediaError);
  try {
    media::NamedCamera("fisheye");
  } catch (const media::MediaError& e) {
    EXPECT_STREQ(e.what(), "unknown camera 'fisheye' (expected one of: iso, front, side, top)");
  }
  int w = 0, h = 0;
  EXPECT_THROW(media::ParseSize("0x0", &w, &h), media::MediaError);
  EXPECT_THROW(media::ParseSize("640x", &w, &h), media::MediaError);
  EXPECT_THROW(media::ParseSize("641x480", &w, &h), media::MediaError);
  media::ParseSize("640x480", &w, &h);
  EXPECT_EQ(w, 640);
  render::RendererOptions ro;
  ro.width = 0;
  EXPECT_THROW(render::Renderer r(ro), render::RenderError);
  Arm arm;
  media::Recorder rec(*arm.world, arm.automaton, Small());
  EXPECT_THROW(rec.Begin("/nonexistent/dir/v.mp4"), media::MediaError);
}

class Video : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::TempDir(); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Probe(const std::string& path) {
    testing::RunResult r = testing::Run(
        {"/usr/bin/ffprobe", "-v", "error", "-select_streams", "v:0", "-count_frames",
         "-show_entries", "stream=codec_name,width,height,nb_read_frames", "-of", "csv=p=0", path});
    return r.out;
  }
  std::string dir_;
};

TEST_F(Video, ReplayWritesH264WithMoovFirst) {
  std::string demos = dir_ + "/d.h5", video = dir_ + "/v.mp4";
  ASSERT_EQ(testing::Run({testing::AgrlBinary(), "demos", "generate", "--task",
                          testing::SourceDir() + "/assets/tasks/task1.yaml", "--n", "1", "--env",
                          "point", "--out", demos})
                .exit_code,
            0);
  sim::DemoFile f = sim::ReadDemoFile(demos);
  int states = f.demos[0].length() + 1;
  testing::RunResult r = testing::Run(
      {testing::AgrlBinary(), "replay", demos, "--demo", "0", "--out", video, "--size", "320x160"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Probe(video), "h264,320,160," + std::to_string(states) + "\n");
  // moov before mdat: streamable.
  FILE* fp = std::fopen(video.c_str(), "rb");
  std::string head(4096, '\0');
  head.resize(std::fread(head.data(), 1, head.size(), fp));
  std::fclose(fp);
  ASSERT_NE(head.find("moov"), std::string::npos);
  ASSERT_NE(head.find("mdat"), std::string::npos);
  EXPECT_LT(head.find("moov"), head.find("mdat"));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  r = testing::Run({testing::AgrlBinary(), "replay", demos, "--out", "/nonexistent/v.mp4"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot write /nonexistent/v.mp4"), std::string::npos) << r.err;
  r = testing::Run({testing::AgrlBinary(), "replay", demos, "--demo", "5", "--out", video});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--demo 5 is out of range"), std::string::npos) << r.err;
  r = testing::Run({testing::AgrlBinary(), "replay", demos, "--out", video, "--camera", "fisheye"});
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(Video, InterruptedReplayLeavesAFinishedFile) {
  std::string demos = dir_ + "/d.h5", video = dir_ + "/v.mp4";
  ASSERT_EQ(testing::Run({testing::AgrlBinary(), "demos", "generate", "--task",
                          testing::SourceDir() + "/assets/tasks/task2.yaml", "--n", "20", "--env",
                          "point", "--out", demos})
                .exit_code,
            0);
  pid_t pid = fork();
  if (pid == 0) {
    int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execl(testing::AgrlBinary().c_str(), "agrl", "replay", demos.c_str(), "--all", "--out",
          video.c_str(), "--size", "320x160", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until frames are being written, then interrupt.
  for (int i = 0; i < 600; ++i) {
    bool started = false;
    for (const auto& e : fs::directory_iterator(dir_))
      started = started || e.path().string().find(".tmp.") != std::string::npos;
    if (started) break;
    usleep(10000);
  }
  usleep(300000);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);  // interrupted, reported as such
  std::string probe = Probe(video);
  ASSERT_EQ(probe.rfind("h264,320,160,", 0), 0u) << probe;
  int frames = std::stoi(probe.substr(13));
  EXPECT_GT(frames, 0);
  sim::DemoFile f = sim::ReadDemoFile(demos);
  int all = 0;
  for (const auto& d : f.demos) all += d.length() + 1;
  EXPECT_LT(frames, all);
}

}  // namespace
}  // namespace agrl
