// Benchmarks of fsa: robustness throughput (against the brute-force
// definitions), and automaton construction side by side with MONA (the
// first-order encoding of LTLf that LTLf2DFA feeds it), in the same run.
// After the Google Benchmark table it prints a summary with the ratios.
//
//   build/bench/fsa_bench                       # everything
//   AGRL_BENCH_MONA_CHAIN_MAX=18 build/bench/fsa_bench   # MONA chain up to n=18 (37 s)

#include <benchmark/benchmark.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <string>

#include "fsa/automaton.h"
#include "fsa/parse.h"
#include "fsa/robustness.h"
#include "tests/support/brute_force.h"

namespace {

using namespace agrl;

const char* kTask1 = "F (red & F (green & F blue))";
const char* kTask2 = "F red & F green & F blue";

struct Task {
  fsa::PredicateTable preds;
  fsa::Formula phi;
};

std::unique_ptr<Task> MakeTask(const char* text) {
  auto t = std::make_unique<Task>();
  t->preds.Define("red", fsa::Source{"bench", "dist_red < 0.05"});
  t->preds.Define("green", fsa::Source{"bench", "dist_green < 0.05"});
  t->preds.Define("blue", fsa::Source{"bench", "dist_blue < 0.05"});
  fsa::ParseOptions o;
  o.predicates = &t->preds;
  t->phi = fsa::Parse(text, o).formula;
  return t;
}

fsa::Trace RandomDistances(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> d(0.0, 1.0);
  Eigen::MatrixXd v(n, 3);
  for (int t = 0; t < n; ++t)
    for (int f = 0; f < 3; ++f) v(t, f) = d(rng);
  return fsa::Trace({"dist_red", "dist_green", "dist_blue"}, v);
}

void BM_Robustness(benchmark::State& state, const char* formula) {
  auto task = MakeTask(formula);
  fsa::Trace tr = RandomDistances(static_cast<int>(state.range(0)), 1);
  fsa::RobustnessEvaluator e(task->phi, tr.names());
  benchmark::DoNotOptimize(e.Robustness(tr));  // warm the buffers
  for (auto _ : state) benchmark::DoNotOptimize(e.Robustness(tr));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK_CAPTURE(BM_Robustness, task1, kTask1)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Robustness, task2, kTask2)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMicrosecond);

void BM_RobustnessBrute(benchmark::State& state, const char* formula) {
  auto task = MakeTask(formula);
  fsa::Trace tr = RandomDistances(static_cast<int>(state.range(0)), 1);
  for (auto _ : state) benchmark::DoNotOptimize(testing::BruteRobustness(task->phi, tr, 1e300));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK_CAPTURE(BM_RobustnessBrute, task1, kTask1)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_RobustnessBrute, task2, kTask2)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// F(p1 & F(p2 & ... F pn)) and F p1 & ... & F pn over free atoms.
std::string Chain(int n, bool mona) {
  if (mona) {
    std::string s;
    for (int i = 1; i <= n; ++i) {
      std::string prev = i == 1 ? "0" : "v" + std::to_string(i - 1);
      std::string v = "v" + std::to_string(i);
      s += "(ex1 " + v + ": " + prev + "<=" + v + " & " + v + "<=max($) & " + v + " in P" +
           std::to_string(i) + (i < n ? " & " : "");
    }
    return s + std::string(static_cast<size_t>(n), ')');
  }
  std::string s = "p" + std::to_string(n);
  for (int i = n - 1; i >= 1; --i) s = "p" + std::to_string(i) + " & F (" + s + ")";
  return "F (" + s + ")";
}
std::string Conj(int n, bool mona) {
  std::string s;
  for (int i = 1; i <= n; ++i) {
    if (i > 1) s += " & ";
    if (mona) {
      std::string v = "v" + std::to_string(i);
      s += "(ex1 " + v + ": 0<=" + v + " & " + v + "<=max($) & " + v + " in P" + std::to_string(i) +
           ")";
    } else {
      s += "F p" + std::to_string(i);
    }
  }
  return s;
}

fsa::Formula FreeFormula(const std::string& text) {
  fsa::ParseOptions o;
  o.free_atoms = true;
  return fsa::Parse(text, o).formula;
}

void BM_Build(benchmark::State& state, bool chain) {
  int n = static_cast<int>(state.range(0));
  fsa::Formula phi = FreeFormula(chain ? Chain(n, false) : Conj(n, false));
  int states = 0;
  for (auto _ : state) {
    fsa::Automaton a = fsa::Automaton::Build(phi);
    states = a.num_states();
    benchmark::DoNotOptimize(states);
  }
  state.counters["states"] = states;
}
BENCHMARK_CAPTURE(BM_Build, chain, true)->DenseRange(2, 20, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Build, conj, false)->DenseRange(2, 14, 1)->Unit(benchmark::kMillisecond);

void BM_BuildPaper(benchmark::State& state, const char* formula) {
  auto task = MakeTask(formula);
  for (auto _ : state) benchmark::DoNotOptimize(fsa::Automaton::Build(task->phi).num_states());
}
BENCHMARK_CAPTURE(BM_BuildPaper, task1, kTask1)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_BuildPaper, task2, kTask2)->Unit(benchmark::kMicrosecond);

bool HaveMona() { return std::system("command -v mona >/dev/null 2>&1") == 0; }

// Wall time of `mona -q -u -w FILE > /dev/null`, as LTLf2DFA runs it.
void BM_Mona(benchmark::State& state, bool chain) {
  int n = static_cast<int>(state.range(0));
  if (!HaveMona()) {
    state.SkipWithError("mona not installed (scripts/deps.sh bench)");
    return;
  }
  std::string path = "/tmp/agrl_bench_" + std::to_string(getpid()) + ".mona";
  {
    std::ofstream out(path);
    out << "m2l-str;\nvar2 ";
    for (int i = 1; i <= n; ++i) out << (i > 1 ? ", " : "") << "P" << i;
    out << ";\n" << (chain ? Chain(n, true) : Conj(n, true)) << ";\n";
  }
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    pid_t pid = fork();
    if (pid == 0) {
      if (freopen("/dev/null", "w", stdout) == nullptr) _exit(126);
      execlp("mona", "mona", "-q", "-u", "-w", path.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    auto t1 = std::chrono::steady_clock::now();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      state.SkipWithError("mona failed (out of memory?)");
      break;
    }
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
  }
  std::remove(path.c_str());
}

int EnvInt(const char* name, int def) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::atoi(v) : def;
}

// Collects mean real time per benchmark for the summary.
class Collector : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      double seconds = r.GetAdjustedRealTime();
      switch (r.time_unit) {
        case benchmark::kNanosecond:
          seconds *= 1e-9;
          break;
        case benchmark::kMicrosecond:
          seconds *= 1e-6;
          break;
        case benchmark::kMillisecond:
          seconds *= 1e-3;
          break;
        default:
          break;
      }
      times[r.benchmark_name()] = seconds;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> times;
};

}  // namespace

int main(int argc, char** argv) {
  int chain_max = EnvInt("AGRL_BENCH_MONA_CHAIN_MAX", 16);
  int conj_max = EnvInt("AGRL_BENCH_MONA_CONJ_MAX", 14);
  benchmark::RegisterBenchmark("BM_Mona/chain", BM_Mona, true)
      ->DenseRange(2, chain_max, 1)
      ->UseManualTime()
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_Mona/conj", BM_Mona, false)
      ->DenseRange(2, conj_max, 1)
      ->UseManualTime()
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  Collector rep;
  benchmark::RunSpecifiedBenchmarks(&rep);

  auto& t = rep.times;
  auto get = [&](const std::string& k) {
    auto it = t.find(k);
    return it == t.end() ? -1.0 : it->second;
  };
  std::printf("\n== summary ==\n");
  for (const char* task : {"task1", "task2"}) {
    std::printf("robustness %s:", task);
    for (int n : {1000, 10000, 100000, 1000000}) {
      double s = get("BM_Robustness/" + std::string(task) + "/" + std::to_string(n));
      if (s > 0) std::printf("  n=%d %.0f M states/s", n, n / s / 1e6);
    }
    double s5 = get("BM_Robustness/" + std::string(task) + "/100000");
    double s6 = get("BM_Robustness/" + std::string(task) + "/1000000");
    double s3 = get("BM_Robustness/" + std::string(task) + "/1000");
    double b3 = get("BM_RobustnessBrute/" + std::string(task) + "/1000/iterations:1");
    if (s5 > 0 && s6 > 0) std::printf("\n  growth 1e5 -> 1e6: %.1fx (linear: 10x)", s6 / s5);
    if (s3 > 0 && b3 > 0)
      std::printf("\n  brute force at 1e3: %.1f ms, ratio %.0fx", b3 * 1e3, b3 / s3);
    std::printf("\n");
  }
  for (const char* family : {"chain", "conj"}) {
    std::printf("construction %s (ours vs MONA):\n", family);
    for (int n = 2; n <= 20; ++n) {
      double ours = get("BM_Build/" + std::string(family) + "/" + std::to_string(n));
      double mona = get("BM_Mona/" + std::string(family) + "/" + std::to_string(n) +
                        "/iterations:1/manual_time");
      if (ours < 0) continue;
      std::printf("  n=%2d  ours %10.3f ms", n, ours * 1e3);
      if (mona > 0) std::printf("  mona %10.3f ms  speedup %8.1fx", mona * 1e3, mona / ours);
      std::printf("\n");
    }
  }
  std::printf("paper formulas: task1 %.1f us, task2 %.1f us\n", get("BM_BuildPaper/task1") * 1e6,
              get("BM_BuildPaper/task2") * 1e6);
  benchmark::Shutdown();
  return 0;
}
