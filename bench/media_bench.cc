// Frames per second of the recording pipeline at 640x480 and 1280x720:
// render only (shadows, 4x MSAA), render + overlay, render + overlay +
// H.264 encode; and of the live terminal views (render + overlay + chafa
// encoding per view mode, at the sizes agrl teleop uses). For one core:
// LP_NUM_THREADS=1 build/bench/media_bench (llvmpipe otherwise rasterises
// on every core; chafa is set to one thread).

#include <benchmark/benchmark.h>
#include <unistd.h>

#include "app/task/data_dir.h"
#include "app/task/task.h"
#include "app/task/worlds.h"
#include "media/media.h"
#include "media/terminal.h"

namespace {

using namespace agrl;

struct Fixture {
  std::unique_ptr<sim::World> world = task::MakeWorld("arm", 100);
  task::Task task = task::LoadTask(task::DataPath("tasks/task1.yaml"), world->feature_names());
  fsa::Automaton automaton = fsa::Automaton::Build(task.formula());
};

void Run(benchmark::State& state, int mode) {
  Fixture f;
  const int h = static_cast<int>(state.range(0)), view_w = h * 4 / 3;
  media::RecorderOptions o;
  o.height = h;
  o.width = mode == 0 ? view_w : view_w + view_w / 2;  // the panel takes a third more
  o.shadow_map = static_cast<int>(state.range(1));
  media::Recorder rec(*f.world, f.automaton, o);
  std::string path = "/tmp/agrl_media_bench_" + std::to_string(getpid()) + ".mp4";
  if (mode == 2) rec.Begin(path);
  media::StepInfo info;
  info.atom_rho = {-0.3, -0.2, -0.1};
  std::vector<double> a = {0.3, -0.2, 0.4, 0.2, -0.3, 0.5, 0.6};
  f.world->Reset(1);
  int t = 0;
  for (auto _ : state) {
    if (f.world->Step(a.data()).done()) f.world->Reset(++t);
    info.step = f.world->step_count();
    if (mode == 0) {
      benchmark::DoNotOptimize(rec.View(*f.world));
    } else if (mode == 1) {
      benchmark::DoNotOptimize(rec.Compose(*f.world, info));
    } else {
      rec.Frame(*f.world, info);
    }
  }
  if (mode == 2) {
    rec.Finish();
    std::remove(path.c_str());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_RenderOnly(benchmark::State& s) { Run(s, 0); }
void BM_RenderOverlay(benchmark::State& s) { Run(s, 1); }
void BM_RenderOverlayEncode(benchmark::State& s) { Run(s, 2); }
// Args: height (480 -> 640x480 view, 720 -> 960x720 ... see below), shadow map size.
BENCHMARK(BM_RenderOnly)
    ->Args({480, 2048})
    ->Args({480, 1024})
    ->Args({480, 0})
    ->Args({720, 1024})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RenderOverlay)
    ->Args({480, 1024})
    ->Args({720, 1024})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RenderOverlayEncode)
    ->Args({480, 1024})
    ->Args({720, 1024})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The live view: the frame the terminal view renders (1 sample, 1024
// shadow map, as TerminalView lays it out) and its encoding for the
// terminal. Args: view mode, frame width (height = width / 2), cells.
void BM_TerminalView(benchmark::State& state) {
  Fixture f;
  const auto view = static_cast<media::TermView>(state.range(0));
  media::RecorderOptions o;
  o.width = static_cast<int>(state.range(1));
  o.height = o.width / 2;
  o.samples = 1;
  o.shadow_map = 1024;
  const int cols = static_cast<int>(state.range(2)), rows = static_cast<int>(state.range(3));
  media::Recorder rec(*f.world, f.automaton, o);
  media::TerminalImage encoder(view);
  media::StepInfo info;
  info.atom_rho = {-0.3, -0.2, -0.1};
  std::vector<double> a = {0.3, -0.2, 0.4, 0.2, -0.3, 0.5, 0.6};
  f.world->Reset(1);
  int t = 0;
  size_t bytes = 0;
  for (auto _ : state) {
    if (f.world->Step(a.data()).done()) f.world->Reset(++t);
    info.step = f.world->step_count();
    render::Image frame = rec.Compose(*f.world, info);
    bytes += encoder.Encode(frame, cols, rows, 10, 20).size();
  }
  state.SetLabel(media::ViewName(view));
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["KB/frame"] =
      static_cast<double>(bytes) / 1024.0 / static_cast<double>(state.iterations());
}
// Symbols at 120 x 40 cells (a 480 x 240 frame, as TerminalView renders
// for 120 columns); sixel, kitty and iTerm2 at 640 x 320 (64 x 16 cells of
// 10 x 20 px) and with a 640 x 480 world view (960 x 480, 96 x 24 cells).
BENCHMARK(BM_TerminalView)
    ->Args({static_cast<int>(media::TermView::kSymbolsTrue), 480, 120, 36})
    ->Args({static_cast<int>(media::TermView::kSymbols256), 480, 120, 36})
    ->Args({static_cast<int>(media::TermView::kSixel), 640, 64, 16})
    ->Args({static_cast<int>(media::TermView::kSixel), 960, 96, 24})
    ->Args({static_cast<int>(media::TermView::kKitty), 960, 96, 24})
    ->Args({static_cast<int>(media::TermView::kIterm), 960, 96, 24})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

// A frame's cost by region shape: the point world (no robot meshes to
// hide the difference) with five regions of one shape, 640x480, shadows
// (1024), 4x MSAA. Arg: 0 disks, 1 target spheres, 2 target boxes,
// 3 obstacle boxes.
void BM_RegionShapes(benchmark::State& state) {
  sim::SceneSpec scene = sim::PaperScene(sim::RobotSpec::Type::kPoint);
  scene.regions.clear();
  const char* names[] = {"a", "b", "c", "d", "e"};
  for (int i = 0; i < 5; ++i) {
    sim::RegionSpec r;
    r.name = names[i];
    r.color = Eigen::Vector3f(0.2f * static_cast<float>(i), 0.5f, 0.8f);
    r.at = Eigen::Vector3d(0.5 + 0.1 * i, -0.1 + 0.1 * i, state.range(0) == 0 ? 0.0 : 0.15);
    r.radius = 0.05;
    if (state.range(0) == 1) r.shape = sim::RegionShape::kSphere;
    if (state.range(0) >= 2) r.shape = sim::RegionShape::kBox, r.size = {0.08, 0.08, 0.08};
    if (state.range(0) == 3) r.role = sim::RegionRole::kObstacle;
    scene.regions.push_back(r);
  }
  scene.min_separation = 0.05;
  std::unique_ptr<sim::World> world = task::WorldOf(scene);
  fsa::PredicateTable predicates;  // the view alone: the formula does not matter
  fsa::Automaton automaton =
      fsa::Automaton::Build(task::ParseWithPredicates("true", predicates, "bench").formula);
  media::RecorderOptions o;
  o.width = 640;
  o.height = 480;
  o.shadow_map = 1024;
  media::Recorder rec(*world, automaton, o);
  std::vector<double> a = {0.1, 0.05, 0.0};
  world->Reset(1);
  int t = 0;
  for (auto _ : state) {
    if (world->Step(a.data()).done()) world->Reset(++t);
    benchmark::DoNotOptimize(rec.View(*world));
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RegionShapes)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
