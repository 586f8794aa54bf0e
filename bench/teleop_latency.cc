// The latency from a key press to the frame that shows it, in agrl teleop
// as a person's terminal runs it (a pseudo-terminal): '+' and '-' in turn,
// each timed until the status line under the new frame shows the new jog
// speed; and the frames per second of the live view (at most the control
// rate, 20 Hz). A summary, not a Google Benchmark: it times a program.
//
//   build/bench/teleop_latency [--view symbols] [--env arm] [--presses 40] [--size 120x40]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/pty.h"

int main(int argc, char** argv) {
  std::string view = "symbols", env = "arm", size = "120x40";
  int presses = 40;
  for (int i = 1; i + 1 < argc; i += 2) {
    std::string k = argv[i], v = argv[i + 1];
    if (k == "--view")
      view = v;
    else if (k == "--env")
      env = v;
    else if (k == "--presses")
      presses = std::stoi(v);
    else if (k == "--size")
      size = v;
  }
  const int cols = std::stoi(size.substr(0, size.find('x'))),
            rows = std::stoi(size.substr(size.find('x') + 1));
  const std::string out = "/tmp/agrl_latency_" + std::to_string(::getpid()) + ".h5";
  agrl::testing::PtyProcess p(
      {AGRL_BINARY, "teleop", "--task", AGRL_SOURCE_DIR "/assets/tasks/task1.yaml", "--env", env,
       "--out", out, "--view", view},
      cols, rows, {"TERM=xterm-256color"});
  if (!p.WaitFor("ready: a motion key starts recording", 30)) {
    std::fprintf(stderr, "teleop_latency: teleop did not start\n");
    return 1;
  }
  using Clock = std::chrono::steady_clock;
  // Frames per second while recording (the robot moving).
  p.Type("w");
  p.Drain(0.5);
  size_t from = p.output().size();
  auto t0 = Clock::now();
  p.Drain(3.0);
  double secs = std::chrono::duration<double>(Clock::now() - t0).count();
  long frames = 0;
  for (size_t at = p.output().find("\x1b[H", from); at != std::string::npos;
       at = p.output().find("\x1b[H", at + 1))
    ++frames;
  p.Type(" ");
  std::vector<double> ms;
  double speed = 0.2;
  for (int i = 0; i < presses; ++i) {
    p.Drain(0.1 + 0.0173 * (i % 7));  // presses at varying phases of the control period
    const bool up = i % 2 == 0;
    speed = up ? speed * 1.25 : speed / 1.25;
    char want[64];
    std::snprintf(want, sizeof want, "jog stop %.2f m/s", speed);
    from = p.output().size();
    t0 = Clock::now();
    p.Type(up ? "+" : "-");
    if (!p.WaitFor(want, 5, from)) {
      std::fprintf(stderr, "teleop_latency: no frame showed '%s'\n", want);
      return 1;
    }
    ms.push_back(1000 * std::chrono::duration<double>(Clock::now() - t0).count());
  }
  p.Type("q");
  p.Wait();
  std::remove(out.c_str());
  std::remove((out.substr(0, out.size() - 3) + ".keys").c_str());
  std::sort(ms.begin(), ms.end());
  double mean = 0;
  for (double v : ms) mean += v;
  mean /= static_cast<double>(ms.size());
  std::printf(
      "teleop %s, %s, %dx%d cells: %.1f frames/s while moving (control rate 20 Hz); key to frame: "
      "mean %.1f ms, median %.1f ms, 95th percentile %.1f ms, max %.1f ms (%d presses)\n",
      env.c_str(), view.c_str(), cols, rows, frames / secs, mean, ms[ms.size() / 2],
      ms[ms.size() * 95 / 100], ms.back(), presses);
  return 0;
}
