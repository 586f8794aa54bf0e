// Benchmarks of learn: DDPG updates per second on one thread (the paper's
// networks, 3 x 100 ReLU; batch 32 interaction + 32 demonstrations; the arm
// task 1 product sizes: 16 + 5 observation values, 7 actions), the TD3
// variant of the fast preset, behaviour cloning, and the policy's Act().
//   build/bench/learn_bench                 Google Benchmark
//   build/bench/learn_bench --summary       agrl against PyTorch (bench/torch_ddpg.py), same run

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "fsa/automaton.h"
#include "fsa/parse.h"
#include "fsa/robustness.h"
#include "learn/ddpg.h"
#include "learn/replay.h"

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
  state.counters["updates/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Update, ddpg, false)
    ->ArgName("batch")
    ->Arg(64)
    ->Arg(256)
    ->Unit(benchmark::kMicrosecond);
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

// Counterfactual replay on task 2's automaton (8 states, 7 of them active;
// 3 atoms): `rows` env steps of random features in episodes of 100, the
// arm's sizes (16 observation values, 7 actions), 3-step returns.
struct CrmSetup {
  agrl::fsa::Automaton automaton;
  ProductModel model;
  std::unique_ptr<CounterfactualBuffer> buffer;
};

std::unique_ptr<CrmSetup> MakeCrm(int rows) {
  static agrl::fsa::PredicateTable* preds = [] {
    auto* t = new agrl::fsa::PredicateTable;
    for (const char* r : {"red", "green", "blue"})
      t->Define(r, agrl::fsa::Source{"bench", std::string("dist_") + r + " < 0.05"});
    return t;
  }();
  agrl::fsa::ParseOptions o;
  o.predicates = preds;
  auto s = std::make_unique<CrmSetup>(
      CrmSetup{agrl::fsa::Automaton::Build(agrl::fsa::Parse("F red & F green & F blue", o).formula),
               {},
               {}});
  s->model.automaton = &s->automaton;
  s->model.env_obs_size = kObs - 5;
  for (const auto& st : s->automaton.states())
    if (!st.accepting && !st.trap) s->model.active.push_back(st.id);
  s->buffer = std::make_unique<CounterfactualBuffer>(rows, s->model, kAct, 3, 0.99f, false);
  agrl::fsa::AtomEvaluator atoms(s->automaton.atoms(), {"dist_red", "dist_green", "dist_blue"});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 0.4);
  std::vector<float> obs(kObs, 0.1f), act(kAct, 0.2f);
  std::vector<double> rho(s->automaton.atoms().size() + 1);
  for (int i = 0; i < rows; ++i) {
    double f[3] = {u(rng), u(rng), u(rng)};
    uint64_t letter = 0;
    atoms.Evaluate(f, rho.data(), &letter);
    s->buffer->Add(obs.data(), act.data(), obs.data(), {letter, rho.data(), false}, 0,
                   i % 100 == 99);
  }
  return s;
}

void BM_UpdateCrm(benchmark::State& state) {
  auto crm = MakeCrm(100000);
  Agent agent(kObs + 3, kAct, Config(true), 1);  // 16 + 8 one-hot states
  Batch b;
  b.Resize(kObs + 3, kAct, 64);
  std::mt19937_64 rng(1);
  Eigen::VectorXf td;
  for (auto _ : state) {
    crm->buffer->Sample(rng, 64, 0, 0.0, &b);
    benchmark::DoNotOptimize(agent.Update(b, 0, &td));
  }
  state.counters["updates/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_UpdateCrm)->Unit(benchmark::kMicrosecond);

double CrmUpdatesPerSecond(bool td3, int n, int updates) {
  auto crm = MakeCrm(100000);
  Agent agent(kObs + 3, kAct, Config(td3), 1);
  Batch b;
  b.Resize(kObs + 3, kAct, n);
  std::mt19937_64 rng(1);
  Eigen::VectorXf td;
  auto step = [&] {
    crm->buffer->Sample(rng, n, 0, 0.0, &b);
    agent.Update(b, 0, &td);
  };
  for (int i = 0; i < 200; ++i) step();
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < updates; ++i) step();
  return updates / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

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
  std::string cmd = std::string("OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 ") + python +
                    " " AGRL_BENCH_DIR "/torch_ddpg.py --obs " + std::to_string(kObs) + " --act " +
                    std::to_string(kAct) + " --batch " + std::to_string(n) + " --updates " +
                    std::to_string(updates) + " 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  if (!p) return -1;
  char line[256];
  double ups = -1;
  while (std::fgets(line, sizeof line, p.get())) {
    if (std::strncmp(line, "updates_per_second ", 19) == 0) ups = std::atof(line + 19);
    if (std::strncmp(line, "torch ", 6) == 0)
      *version = std::string(line).substr(0, std::strlen(line) - 1);
  }
  return ups;
}

int Summary() {
  std::printf("learn: updates per second, one thread, networks 3 x 100, obs %d, actions %d\n", kObs,
              kAct);
  std::printf("Eigen %d.%d.%d, SIMD: %s (cmake -DAGRL_ARCH=none for the compiler's default)\n",
              EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION,
              Eigen::SimdInstructionSetsInUse());
  std::printf("%-28s %10s %10s %10s\n", "", "batch 64", "(32+32)", "");
  for (int n : {64}) {
    const int updates = 3000;
    double ddpg = UpdatesPerSecond(false, n, updates), td3 = UpdatesPerSecond(true, n, updates);
    std::string version;
    double torch = TorchUpdatesPerSecond(n, updates, &version);
    std::printf("%-28s %10.0f\n", "agrl DDPG (paper preset)", ddpg);
    std::printf("%-28s %10.0f\n", "agrl TD3 (fast preset)", td3);
    const double crm = CrmUpdatesPerSecond(true, n, updates);
    const double crm_ddpg = CrmUpdatesPerSecond(false, n, updates);
    std::printf("%-28s %10.0f   (sampling 7 automaton states, 3-step returns, task 2)\n",
                "agrl TD3 + CRM (no demos)", crm);
    std::printf("%-28s %10.0f   (the same replay, PyTorch's update)\n", "agrl DDPG + CRM",
                crm_ddpg);
    if (torch > 0) {
      std::printf("%-28s %10.0f   (%s)\n", "PyTorch DDPG, same update", torch, version.c_str());
      std::printf("%-28s %10.2fx\n", "agrl DDPG / PyTorch", ddpg / torch);
      std::printf("%-28s %10.2fx\n", "agrl DDPG + CRM / PyTorch", crm_ddpg / torch);
      std::printf("%-28s %10.2fx\n", "agrl TD3 + CRM / PyTorch", crm / torch);
    } else {
      std::printf(
          "PyTorch: not available (Debian: apt-get install python3-torch libopenblas0-pthread)\n");
    }
  }
  const size_t row = CounterfactualBuffer::BytesPerRow(kObs - 5, kAct, 3);
  std::printf(
      "counterfactual replay, task 2 (8 states, 3 atoms), arm sizes: %zu bytes per env step, "
      "%.0f MB at 1M steps (a plain buffer holding the 7 active states' transitions: %.0f MB)\n",
      row, row * 1e6 / 1e6, 7.0 * ((2.0 * (kObs + 3) + kAct) * 4 + 8) * 1e6 / 1e6);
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
