// agrl render | replay | filmstrip: the recorder on sim worlds and
// demonstration files.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "app/task/internal/yaml.h"
#include "app/task/io.h"
#include "app/task/progress.h"
#include "app/task/recording.h"
#include "app/task/scene_file.h"
#include "app/task/task.h"
#include "app/task/worlds.h"
#include "base/printable.h"
#include "base/report.h"
#include "fsa/robustness.h"
#include "media/media.h"
#include "media/terminal.h"
#include "sim/demo_file.h"
#include "sim/scene.h"

namespace agrl::task {

media::RecorderOptions RecorderFlags::Options() const {
  media::RecorderOptions o;
  try {
    media::ParseSize(size, &o.width, &o.height);
    // A preset, or a view the scene names (the recorder checks it against
    // the scene's cameras).
    const auto& presets = media::CameraNames();
    if (std::find(presets.begin(), presets.end(), camera) == presets.end() &&
        !sim::IsViewName(camera))
      media::NamedCamera(camera);  // the message lists the presets
  } catch (const media::MediaError& e) {
    throw InputError(std::string("error: ") + e.what());
  }
  o.camera = camera;
  o.fps = fps;
  return o;
}

std::unique_ptr<DemoSource> OpenDemos(const std::string& path) {
  auto d = std::make_unique<DemoSource>();
  try {
    d->file = sim::ReadDemoFile(path);
  } catch (const sim::DemoFileError& e) {
    throw InputError(e);
  }
  d->task = TaskOfDemoFile(d->file, path);
  d->phi = d->task->formula;
  d->automaton = std::make_unique<fsa::Automaton>(fsa::Automaton::Build(d->phi));
  if (d->file.scene.empty()) {
    d->world = MakeWorld(d->file.env, 100000);  // recorded before scenes: the paper's
  } else {
    YAML::Node node;
    try {
      node = YAML::Load(d->file.scene);
    } catch (const YAML::Exception& e) {
      throw InputError(
          path + ": error: the recorded scene (/data attribute agrl_scene) is not YAML: " + e.msg);
    }
    // Its paths are relative to the file's directory (absolute in files
    // recorded before 2026-12).
    std::string dir = std::filesystem::path(path).parent_path().string();
    sim::SceneSpec scene = ParseScene(node, path + " (recorded scene)", dir.empty() ? "." : dir);
    scene.horizon = 100000;
    d->world = WorldOf(scene);
  }
  if (d->world->feature_names() != d->file.feature_names)
    throw InputError(path +
                     ": error: the demonstrations' features are not those of their recorded scene");
  return d;
}

int CheckDemoIndex(const DemoSource& d, int n, const std::string& path) {
  int count = static_cast<int>(d.file.demos.size());
  if (n < 0 || n >= count)
    throw InputError(
        "error: --demo " + std::to_string(n) + " is out of range: " + base::Printable(path) +
        " has " + std::to_string(count) + " demonstrations (0.." + std::to_string(count - 1) + ")");
  return n;
}

void RunReplay(const std::string& path, int demo, bool all, const std::string& out,
               const RecorderFlags& flags) {
  media::RecorderOptions opts = flags.Options();
  CheckWritable(out);  // before a single frame is rendered
  auto d = OpenDemos(path);
  if (!all) CheckDemoIndex(*d, demo, path);
  media::Recorder rec(*d->world, *d->automaton, opts);
  try {
    rec.Begin(out);
  } catch (const media::MediaError& e) {
    throw InputError(std::string("error: ") + e.what());
  }
  media::InstallInterruptHandler();
  int first = all ? 0 : demo, last = all ? static_cast<int>(d->file.demos.size()) - 1 : demo;
  long total = 0, done = 0;
  for (int k = first; k <= last; ++k) total += d->file.demos[static_cast<size_t>(k)].states.rows();
  ProgressLine progress("frames", total);
  for (int k = first; k <= last && !media::Interrupted(); ++k) {
    const sim::DemoRecord& r = d->file.demos[k];
    std::vector<media::StepInfo> info =
        AnnotateEpisode(*d->automaton, d->phi, d->file.feature_names, r.features);
    sim::ReplayStates(*d->world, r.states, [&](int t, const sim::World& w) {
      if (media::Interrupted()) return;
      info[t].caption = "demo " + std::to_string(k) + " of " +
                        std::to_string(d->file.demos.size()) + "   (" + base::Printable(path) + ")";
      rec.Frame(w, info[t]);
      progress.Update(++done, "demo " + std::to_string(k + 1) + " of " + std::to_string(last + 1));
    });
  }
  progress.Done();
  int frames = rec.Finish();
  base::Out() << "wrote " << base::Printable(out) << " (" << frames << " frames, " << opts.width
              << "x" << opts.height << ", " << opts.fps << " fps"
              << (media::Interrupted() ? ", interrupted" : "") << ")\n";
  if (media::Interrupted())
    throw InputError("interrupted: the video holds the frames written so far");
}

void RunFilmstrip(const std::string& path, int demo, const std::string& out,
                  const RecorderFlags& flags) {
  CheckWritable(out);
  auto d = OpenDemos(path);
  CheckDemoIndex(*d, demo, path);
  media::Recorder rec(*d->world, *d->automaton, flags.Options());
  const sim::DemoRecord& r = d->file.demos[demo];
  std::vector<media::StepInfo> info =
      AnnotateEpisode(*d->automaton, d->phi, d->file.feature_names, r.features);
  sim::ReplayStates(*d->world, r.states, [&](int t, const sim::World& w) {
    bool change = t == 0 || info[t].q != info[t - 1].q;
    if (change) rec.AddFilmstripFrame(w, info[t]);
  });
  rec.WriteFilmstrip(out);
  base::Out() << "wrote " << base::Printable(out) << "\n";
}

void RunRenderFrame(const std::string& task_path, const std::string& env_flag, uint64_t seed,
                    const std::string& out, const RecorderFlags& flags) {
  media::RecorderOptions opts = flags.Options();
  CheckWritable(out);
  TaskWorld tw = LoadTaskWorld(task_path, env_flag);
  const Task& task = tw.task;
  std::unique_ptr<sim::World>& world = tw.world;
  fsa::Automaton a = fsa::Automaton::Build(task.formula());
  world->Reset(seed);
  std::vector<double> f(world->feature_names().size());
  world->Features(f.data());
  Eigen::MatrixXd feats = Eigen::Map<Eigen::MatrixXd>(f.data(), 1, static_cast<long>(f.size()));
  media::StepInfo info = AnnotateEpisode(a, task.formula(), world->feature_names(), feats)[0];
  info.caption = task_path + "   seed " + std::to_string(seed);
  media::Recorder rec(*world, a, opts);
  media::WritePng(out, rec.Compose(*world, info));
  base::Out() << "wrote " << base::Printable(out) << "\n";
}

}  // namespace agrl::task
