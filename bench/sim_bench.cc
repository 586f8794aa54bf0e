// Benchmarks of sim: env steps per second (arm, point), reset cost, the
// demonstrator's time per demonstration, and scaling over threads.
//   build/bench/sim_bench

#include <benchmark/benchmark.h>

#include <random>

#include "app/task/chooser.h"
#include "app/task/data_dir.h"
#include "app/task/scene_file.h"
#include "app/task/task.h"
#include "app/task/task_env.h"
#include "app/task/worlds.h"
#include "sim/demonstrator.h"
#include "sim/world.h"

namespace {

using namespace agrl;

std::unique_ptr<sim::World> Arm(int iterations) {
  sim::SceneSpec c = sim::PaperScene(sim::RobotSpec::Type::kUrdf,
                                     task::DataPath("robots/baxter_arm/baxter_arm.urdf"));
  c.robot.solver_iterations = iterations;
  return sim::MakeWorld(c);
}

void Steps(benchmark::State& state, sim::World& w) {
  std::mt19937_64 rng(1 + state.thread_index());
  std::uniform_real_distribution<double> u(-w.action_limit(), w.action_limit());
  std::vector<double> a(w.action_size());
  uint64_t episode = 0;
  w.Reset(episode);
  for (auto _ : state) {
    for (double& x : a) x = u(rng);
    if (w.Step(a.data()).done()) w.Reset(++episode);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_ArmStep(benchmark::State& state) {
  auto w = Arm(static_cast<int>(state.range(0)));
  Steps(state, *w);
}
BENCHMARK(BM_ArmStep)->ArgName("solver_iterations")->Arg(10)->Arg(4)->Arg(2);
BENCHMARK(BM_ArmStep)->ArgName("solver_iterations")->Arg(10)->Threads(2)->UseRealTime();

void BM_PointStep(benchmark::State& state) {
  auto w = task::MakeWorld("point", 100);
  Steps(state, *w);
}
BENCHMARK(BM_PointStep);
BENCHMARK(BM_PointStep)->Threads(2)->UseRealTime();

// Hindsight relabelling of one arm episode of 100 steps (the paper's
// scene): new centres proposed, and every state's observation and features
// recomputed; what the trainer adds per relabelled episode besides the
// atoms and the rows it stores (one more row per env step relabelled).
void BM_RelabelEpisode(benchmark::State& state) {
  auto w = Arm(10);
  task::WorldEnv env(w.get());
  const learn::RegionRelabeller& rl = *env.relabeller();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-w->action_limit(), w->action_limit());
  std::vector<double> a(w->action_size());
  const int size = rl.state_size();
  std::vector<double> states(static_cast<size_t>(size) * 101), centres(rl.centres_size()),
      moved(centres.size()), obs(w->observation_size()), features(w->feature_names().size());
  env.Reset(3);
  int count = 0;
  for (int t = 0; t <= 100; ++t, ++count) {
    rl.RecordState(states.data() + static_cast<size_t>(t) * size);
    if (t == 100) break;
    for (double& x : a) x = u(rng);
    if (env.Step(a.data()).terminated) {
      ++count;
      break;
    }
  }
  rl.Centres(centres.data());
  for (auto _ : state) {
    rl.Propose(states.data(), count, centres.data(), rng, moved.data());
    for (int t = 0; t < count; ++t)
      rl.Relabel(states.data() + static_cast<size_t>(t) * size, moved.data(), obs.data(),
                 features.data());
    benchmark::DoNotOptimize(features.data());
  }
  state.counters["states"] = count;
  state.SetItemsProcessed(state.iterations() * count);
}
BENCHMARK(BM_RelabelEpisode)->Unit(benchmark::kMicrosecond);

// Worlds from scene files: the paper's, the second arm's, ten regions; and
// the point robot among the ten.
void BM_SceneStep(benchmark::State& state, const char* scene, bool point) {
  sim::SceneSpec s = task::LoadSceneFile(task::DataPath(scene));
  if (point) s = task::WithEnv(s, "point");
  auto w = sim::MakeWorld(s);
  Steps(state, *w);
}
BENCHMARK_CAPTURE(BM_SceneStep, paper_arm, "scenes/paper.yaml", false);
BENCHMARK_CAPTURE(BM_SceneStep, ur5, "scenes/ur5.yaml", false);
BENCHMARK_CAPTURE(BM_SceneStep, ten_disks_arm, "scenes/ten_disks.yaml", false);
BENCHMARK_CAPTURE(BM_SceneStep, ten_disks_point, "scenes/ten_disks.yaml", true);

void BM_Reset(benchmark::State& state, bool arm) {
  auto w = arm ? Arm(10) : task::MakeWorld("point", 100);
  uint64_t s = 0;
  for (auto _ : state) w->Reset(s++);
}
BENCHMARK_CAPTURE(BM_Reset, arm, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Reset, point, false)->Unit(benchmark::kMicrosecond);

void BM_Demonstration(benchmark::State& state, const char* env) {
  auto w = task::MakeWorld(env, 100000);
  task::Task task = task::LoadTask(task::DataPath("tasks/task1.yaml"), w->feature_names());
  fsa::Automaton a = fsa::Automaton::Build(task.formula());
  task::AutomatonChooser chooser(a, w->scene(), w->feature_names());
  uint64_t s = 0;
  double steps = 0;
  for (auto _ : state) steps += sim::Demonstrate(*w, s++, chooser).length();
  state.counters["steps"] = benchmark::Counter(steps / static_cast<double>(state.iterations()));
}
BENCHMARK_CAPTURE(BM_Demonstration, arm, "arm")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Demonstration, point, "point")->Unit(benchmark::kMillisecond);

// A task's env as the Python module steps it (task::TaskEnv): the world, the
// product's reward and observation, and, with `info`, the robustness so far
// that env.step's info reports. bench/python_bench.py sets these
// beside the same loop through Python.
void BM_TaskEnvStep(benchmark::State& state, const char* env, bool info) {
  task::TaskEnvOptions o;
  o.env = env;
  task::TaskEnv e(task::DataPath("tasks/task1.yaml"), o);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-e.action_limit(), e.action_limit());
  std::vector<double> a(static_cast<size_t>(e.action_size())), obs(e.observation_size());
  uint64_t episode = 0;
  e.Reset(episode);
  double sink = 0;
  for (auto _ : state) {
    for (double& x : a) x = u(rng);
    task::TaskEnvStep s = e.Step(a.data());
    e.Observe(obs.data());
    if (info) sink += e.robustness_so_far() + e.atom_rho()[0];
    if (s.terminated || s.truncated) e.Reset(++episode);
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_TaskEnvStep, arm, "arm", false);
BENCHMARK_CAPTURE(BM_TaskEnvStep, arm_info, "arm", true);
BENCHMARK_CAPTURE(BM_TaskEnvStep, point_info, "point", true);

}  // namespace

BENCHMARK_MAIN();
