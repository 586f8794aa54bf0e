// What a command costs to start: wall time and peak memory of one process,
// from fork to exit, for the front (`agrl`) beside agrl-full (every command
// in one binary, what `agrl` was before the split), in the same run. After
// the Google Benchmark table it prints a summary with the ratios.
//
//   build/bench/startup_bench
//   build/bench/startup_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only

#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

namespace {

struct Command {
  const char* name;
  std::vector<std::string> args;  // after the binary
};

// The commands measured; `dir` holds the robustness command's trace and
// predicates.
std::vector<Command> Commands(const std::string& dir) {
  return {
      {"fsa", {"fsa", "F (red & F (green & F blue))"}},
      {"robustness",
       {"robustness", "F (red & F green)", "--trace", dir + "/trace.csv", "--predicates",
        dir + "/predicates.yaml"}},
      {"help", {"--help"}},
      {"train --help", {"train", "--help"}},  // handed over: what the front adds
  };
}

// A trace of 100 steps towards red, then green.
std::string MakeInputs() {
  char tmpl[] = "/tmp/agrl-startup-XXXXXX";
  std::string dir = mkdtemp(tmpl);
  FILE* f = std::fopen((dir + "/trace.csv").c_str(), "w");
  std::fprintf(f, "dist_red,dist_green\n");
  for (int t = 0; t < 100; ++t) std::fprintf(f, "%g,%g\n", 0.5 - 0.005 * t, 0.01 * t);
  std::fclose(f);
  f = std::fopen((dir + "/predicates.yaml").c_str(), "w");
  std::fprintf(f, "predicates:\n  red: dist_red < 0.05\n  green: dist_green < 0.05\n");
  std::fclose(f);
  return dir;
}

// Runs `binary args` with its output to /dev/null; its peak RSS (KB) and
// exit status.
long RunOnce(const std::string& binary, const std::vector<std::string>& args, int* status) {
  std::vector<std::string> words = {binary};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = fork();
  if (pid == 0) {
    int fd = open("/dev/null", O_WRONLY);
    dup2(fd, 1);
    dup2(fd, 2);
    execv(argv[0], argv.data());
    _exit(127);
  }
  struct rusage ru {};
  wait4(pid, status, 0, &ru);
  return ru.ru_maxrss;
}

void BM_Start(benchmark::State& state, const std::string& binary, const Command& c) {
  long rss = 0;
  for (auto _ : state) {
    int status = 0;
    rss = RunOnce(binary, c.args, &status);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      state.SkipWithError((binary + " " + c.name + " failed").c_str());
      return;
    }
  }
  state.counters["peak_MB"] = static_cast<double>(rss) / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string front = AGRL_BINARY_DIR "/agrl", full = AGRL_BINARY_DIR "/agrl-full";
  const std::string dir = MakeInputs();
  const std::vector<Command> commands = Commands(dir);
  for (const Command& c : commands)
    for (const auto& [label, binary] : {std::pair{"agrl", front}, std::pair{"agrl-full", full}})
      benchmark::RegisterBenchmark(
          (std::string("BM_Start/") + label + "/" + c.name).c_str(),
          [binary = binary, &c](benchmark::State& s) { BM_Start(s, binary, c); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MinTime(1.0);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  // The summary: each command's start, front against agrl-full, by a fresh
  // series of 15 runs each, alternating (medians).
  std::printf("\nstart-up, median of 15 alternating runs (wall ms, peak MB):\n");
  std::printf("  %-14s %10s %10s %10s %10s %8s\n", "command", "agrl ms", "agrl MB", "full ms",
              "full MB", "ratio");
  for (const Command& c : commands) {
    std::vector<double> t[2];
    long mb[2] = {0, 0};
    for (int i = 0; i < 15; ++i)
      for (int b = 0; b < 2; ++b) {
        int status = 0;
        timespec a{}, z{};
        clock_gettime(CLOCK_MONOTONIC, &a);
        mb[b] = RunOnce(b == 0 ? front : full, c.args, &status);
        clock_gettime(CLOCK_MONOTONIC, &z);
        t[b].push_back((z.tv_sec - a.tv_sec) * 1e3 + (z.tv_nsec - a.tv_nsec) * 1e-6);
      }
    for (auto& v : t) std::sort(v.begin(), v.end());
    std::printf("  %-14s %10.1f %10.1f %10.1f %10.1f %7.1fx\n", c.name, t[0][7], mb[0] / 1024.0,
                t[1][7], mb[1] / 1024.0, t[1][7] / t[0][7]);
  }
  for (const char* f : {"/trace.csv", "/predicates.yaml"}) std::remove((dir + f).c_str());
  rmdir(dir.c_str());
  return 0;
}
