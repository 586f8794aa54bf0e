// Benchmarks of learn: DDPG updates per second on one thread (the paper's
// networks, 3 x 100 ReLU; batch 32 interaction + 32 demonstrations; the arm
// task 1 product sizes: 16 + 5 observation values, 7 actions), the TD3
// variant of the fast preset, behaviour cloning, and the policy's Act().
//   build/bench/learn_bench                 Google Benchmark
//   build/bench/learn_bench --summary       agrl against PyTorch (bench/torch_ddpg.py), same run

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <unistd.h>

#include "learn/ddpg.h"

namespace {

using namespace agrl::learn;

constexpr int kObs = 21, kAct = 7;

Batch RandomBatch(int n) {
  Batch b;
  b.Resize(kObs, kAct, n);
  b.obs.setRandom();
  b.next_obs.setRandom();
  b.actions.setRandom();
  b.rewards.setRandom();
  b.discount.setConstant(0.99f);
  b.weights.setOnes();
  return b;
}

AgentConfig Config(bool td3) {
  AgentConfig c;
  c.critic_warmup = 0;
  if (td3) {
    c.twin_critics = true;
    c.policy_delay = 2;
    c.normalize_q = true;
  }
  return c;
}

void BM_Update(benchmark::State& state, bool td3) {
  const int n = static_cast<int>(state.range(0));
  Agent agent(kObs, kAct, Config(td3), 1);
  Batch b = RandomBatch(n);
  Eigen::VectorXf td;
  for (auto _ : state) benchmark::DoNotOptimize(agent.Update(b, n / 2, &td));
  state.SetItemsProcessed(state.iterations());
  state.counters["updates/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Update, ddpg, false)->ArgName("batch")->Arg(64)->Arg(256)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Update, td3, true)->ArgName("batch")->Arg(64)->Unit(benchmark::kMicrosecond);

void BM_CloneStep(benchmark::State& state) {
  Agent agent(kObs, kAct, Config(false), 1);
  Batch b = RandomBatch(64);
  for (auto _ : state) benchmark::DoNotOptimize(agent.CloneStep(b));
}
BENCHMARK(BM_CloneStep)->Unit(benchmark::kMicrosecond);

void BM_Act(benchmark::State& state) {
  Agent agent(kObs, kAct, Config(false), 1);
  float obs[kObs] = {}, act[kAct];
  for (auto _ : state) {
    agent.Act(obs, act);
    benchmark::DoNotOptimize(act[0]);
  }
}
BENCHMARK(BM_Act);

double UpdatesPerSecond(bool td3, int n, int updates) {
  Agent agent(kObs, kAct, Config(td3), 1);
  Batch b = RandomBatch(n);
  Eigen::VectorXf td;
  for (int i = 0; i < 200; ++i) agent.Update(b, n / 2, &td);
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < updates; ++i) agent.Update(b, n / 2, &td);
  return updates / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Runs the PyTorch reference; -1 when python3 or torch is missing.
double TorchUpdatesPerSecond(int n, int updates, std::string* version) {
  // Debian's python3 (python3-torch installs there), not a python3 earlier in PATH.
  const char* python = access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
  std::string cmd = std::string("OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 ") + python + " " AGRL_BENCH_DIR "/torch_ddpg.py --obs " +
                    std::to_string(kObs) + " --act " + std::to_string(kAct) + " --batch " + std::to_string(n) +
                    " --updates " + std::to_string(updates) + " 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  if (!p) return -1;
  char line[256];
  double ups = -1;
  while (std::fgets(line, sizeof line, p.get())) {
    if (std::strncmp(line, "updates_per_second ", 19) == 0) ups = std::atof(line + 19);
    if (std::strncmp(line, "torch ", 6) == 0) *version = std::string(line).substr(0, std::strlen(line) - 1);
  }
  return ups;
}

int Summary() {
  std::printf("learn: updates per second, one thread, networks 3 x 100, obs %d, actions %d\n", kObs, kAct);
  std::printf("Eigen %d.%d.%d, SIMD: %s (cmake -DAGRL_ARCH=none for the compiler's default)\n", EIGEN_WORLD_VERSION,
              EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, Eigen::SimdInstructionSetsInUse());
  std::printf("%-28s %10s %10s %10s\n", "", "batch 64", "(32+32)", "");
  for (int n : {64}) {
    const int updates = 3000;
    double ddpg = UpdatesPerSecond(false, n, updates), td3 = UpdatesPerSecond(true, n, updates);
    std::string version;
    double torch = TorchUpdatesPerSecond(n, updates, &version);
    std::printf("%-28s %10.0f\n", "agrl DDPG (paper preset)", ddpg);
    std::printf("%-28s %10.0f\n", "agrl TD3 (fast preset)", td3);
    if (torch > 0) {
      std::printf("%-28s %10.0f   (%s)\n", "PyTorch DDPG, same update", torch, version.c_str());
      std::printf("%-28s %10.2fx\n", "agrl DDPG / PyTorch", ddpg / torch);
    } else {
      std::printf("PyTorch: not available (Debian: apt-get install python3-torch libopenblas0-pthread)\n");
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--summary") == 0) return Summary();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
