#include "app/live/replay_view.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "app/live/terminal_view.h"
#include "app/task/io.h"
#include "app/task/recording.h"
#include "base/printable.h"
#include "media/media.h"
#include "media/terminal.h"

namespace agrl::live {

using task::AnnotateEpisode;
using task::CheckDemoIndex;
using task::InputError;
using task::OpenDemos;

void RunReplayTerminal(const std::string& path, int demo, const std::string& view_name) {
  media::TermView view;
  try {
    view = media::ParseView(view_name, media::ProcessEnvironment());
  } catch (const media::MediaError& e) {
    throw InputError(std::string("error: ") + e.what());
  }
  auto d = OpenDemos(path);
  CheckDemoIndex(*d, demo, path);
  const int count = static_cast<int>(d->file.demos.size());
  std::unique_ptr<media::Terminal> term =
      OpenTerminal("replay --view", "--out FILE.mp4 records a video instead");
  media::Terminal& terminal = *term;
  TerminalView screen(view, &terminal, *d->world, *d->automaton);
  const double period = d->world->control_period();
  using Clock = std::chrono::steady_clock;
  int k = demo, t = 0;
  bool paused = false, quit = false;
  std::vector<media::StepInfo> info;
  int annotated = -1;
  std::vector<double> s;
  auto deadline = Clock::now();
  while (!quit && !media::Interrupted()) {
    const sim::DemoRecord& r = d->file.demos[static_cast<size_t>(k)];
    if (annotated != k) {
      info = AnnotateEpisode(*d->automaton, d->phi, d->file.feature_names, r.features);
      annotated = k;
    }
    const int n = static_cast<int>(r.states.rows());
    t = std::clamp(t, 0, n - 1);
    s.resize(static_cast<size_t>(r.states.cols()));
    for (int c = 0; c < r.states.cols(); ++c) s[static_cast<size_t>(c)] = r.states(t, c);
    d->world->RestoreState(s);
    media::StepInfo si = info[static_cast<size_t>(t)];
    si.caption = "demo " + std::to_string(k) + " of " + std::to_string(count) + "   (" +
                 base::Printable(path) + ")";
    const auto& st = d->automaton->states()[static_cast<size_t>(si.q)];
    char clock[64];
    std::snprintf(clock, sizeof clock, "%.2f / %.2f s", t * period, (n - 1) * period);
    screen.Draw(*d->world, si,
                {"demo " + std::to_string(k) + " of " + std::to_string(count) + "   step " +
                     std::to_string(t) + " / " + std::to_string(n - 1) + "   " + clock + "   " +
                     st.name + (paused ? "   paused" : ""),
                 "D_q: " + d->automaton->GuardText(st.reward_guard),
                 "space pause  ,/. step  left/right 1 s  [/] demo  0 start  q quit"});
    deadline += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
    const auto now = Clock::now();
    if (deadline < now) deadline = now;  // behind: no catching up in bursts
    for (;;) {
      int wait = paused ? 200
                        : static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                               deadline - Clock::now())
                                               .count());
      bool moved = false;
      for (const auto& key : terminal.ReadKeys(std::max(0, wait))) {
        moved = true;
        if (key == "q" || key == "ctrl-c" || key == "escape")
          quit = true;
        else if (key == "space")
          paused = !paused;
        else if (key == ".")
          paused = true, ++t;
        else if (key == ",")
          paused = true, --t;
        else if (key == "right")
          t += static_cast<int>(std::lround(1.0 / period));
        else if (key == "left")
          t -= static_cast<int>(std::lround(1.0 / period));
        else if (key == "0")
          t = 0;
        else if (key == "]" && k + 1 < count)
          ++k, t = 0;
        else if (key == "[" && k > 0)
          --k, t = 0;
        else
          moved = false;
      }
      if (quit || media::Interrupted() || moved) break;
      if (!paused && Clock::now() >= deadline) {
        if (t + 1 < n)
          ++t;
        else if (k + 1 < count)
          ++k, t = 0;  // on to the next demonstration
        else
          paused = true;  // the end: stay on the last frame
        break;
      }
      if (paused && terminal.TakeResize()) break;
    }
  }
  terminal.Restore();
}

}  // namespace agrl::live
