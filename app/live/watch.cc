// agrl watch: progress, ETA, the last evaluation, sparklines of success and
// robustness, the latest evaluation frame; for an experiment one line per
// run. Read-only.

#include "app/live/watch.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "app/experiment/training.h"
#include "app/live/terminal_view.h"
#include "app/task/internal/yaml.h"
#include "app/task/io.h"
#include "base/printable.h"
#include "base/report.h"
#include "media/media.h"
#include "media/terminal.h"

namespace agrl::live {

using experiment::ParseProgressCsv;
using task::InputError;
using task::LockHolder;
using task::ReadFile;
using task::ReadYaml;

namespace {

namespace fs = std::filesystem;

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string Thousands(long long v) {
  std::string s = std::to_string(v), out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (i > 0 && (s.size() - i) % 3 == 0) out += ',';
    out += s[i];
  }
  return out;
}

std::string Duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

std::string Bar(double fraction, int width) {
  fraction = std::clamp(fraction, 0.0, 1.0);
  int full = static_cast<int>(std::lround(fraction * width));
  return "[" + std::string(static_cast<size_t>(full), '#') +
         std::string(static_cast<size_t>(width - full), '-') + "]";
}

// The process that holds the run's lock, from the pid agrl train wrote
// into .lock (reading it takes no lock: a watch never stops a train).
bool WriterAlive(const fs::path& dir) {
  // Not through a link, never blocking (a FIFO planted there is no lock).
  const int fd = open((dir / ".lock").c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return false;
  char text[32] = "";
  struct stat st;
  const ssize_t n = fstat(fd, &st) == 0 && S_ISREG(st.st_mode) ? pread(fd, text, 31, 0) : -1;
  close(fd);
  text[n > 0 ? n : 0] = '\0';
  const long pid = std::strtol(text, nullptr, 10);
  if (pid <= 0) return false;
  if (kill(static_cast<pid_t>(pid), 0) != 0 && errno != EPERM) return false;
  // The pid must still be an agrl (pids are reused).
  std::ifstream cmd("/proc/" + std::to_string(pid) + "/cmdline");
  std::string argv0;
  std::getline(cmd, argv0, '\0');
  return argv0.find("agrl") != std::string::npos;
}

}  // namespace

std::string RunStateName(RunState s) {
  switch (s) {
    case RunState::kQueued:
      return "queued";
    case RunState::kRunning:
      return "running";
    case RunState::kStopped:
      return "stopped";
    case RunState::kFailed:
      return "failed";
    case RunState::kDone:
      return "done";
  }
  return "?";
}

double RunStatus::rate() const {
  if (rows.size() < 2) return 0;
  const auto& a = rows.front();
  const auto& b = rows.back();
  return b.seconds > a.seconds
             ? static_cast<double>(b.env_steps - a.env_steps) / (b.seconds - a.seconds)
             : 0;
}

RunStatus ReadRunStatus(const std::string& dir_text) {
  const fs::path dir(dir_text);
  RunStatus r;
  r.dir = dir_text;
  // Shown on a terminal: control characters as escapes, a long name cut.
  r.name = base::Printable(
      dir.filename().empty() ? dir.parent_path().filename().string() : dir.filename().string(), 60);
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError("error: " + base::Printable(dir_text) +
                     " is not a directory (expected a run or an experiment)");
  const fs::path cfg = dir / "config.yaml";
  if (fs::exists(cfg)) {
    try {
      YAML::Node c = ReadYaml(cfg.string());
      if (c["total_steps"]) r.total_steps = c["total_steps"].as<long long>();
      if (c["formula"]) r.formula = c["formula"].as<std::string>();
      if (c["env"]) r.env = c["env"].as<std::string>();
      if (c["preset"]) r.preset = c["preset"].as<std::string>();
    } catch (const YAML::Exception&) {
      // Being written (it is replaced atomically, so rarely): next look.
    } catch (const InputError&) {
      // Not a regular file, or unreadable: the run shows without it.
    }
  }
  if (fs::exists(dir / "progress.csv")) {
    std::string text;
    try {
      text = ReadFile((dir / "progress.csv").string());
    } catch (const InputError&) {
    }
    // Up to the last complete line: agrl train may be appending the next.
    const size_t end = text.rfind('\n');
    text = end == std::string::npos ? "" : text.substr(0, end + 1);
    if (!text.empty()) r.rows = ParseProgressCsv(text, (dir / "progress.csv").string(), LLONG_MAX);
  }
  fs::file_time_type newest{};
  if (fs::is_directory(dir / "videos", ec))
    for (const auto& e : fs::directory_iterator(dir / "videos", ec)) {
      const std::string name = e.path().filename().string();
      if (e.path().extension() != ".mp4" || name.find(".tmp.") != std::string::npos) continue;
      auto t = e.last_write_time(ec);
      if (r.latest_video.empty() || t > newest) newest = t, r.latest_video = e.path().string();
    }
  const bool running = WriterAlive(dir);
  if (running)
    r.state = RunState::kRunning;
  else if (fs::exists(dir / "checkpoints" / "final.h5"))
    r.state = RunState::kDone;
  else if (fs::exists(dir / "checkpoints" / "last.h5"))
    r.state = RunState::kStopped;
  else if (!r.rows.empty() || fs::exists(dir / "train.log")) {
    // Begun, never checkpointed, nobody writing: it failed (train.log says why).
    r.state = RunState::kFailed;
  }
  if (!running && fs::exists(dir / "train.log")) {
    std::string log;
    try {
      log = ReadFile((dir / "train.log").string());
    } catch (const InputError&) {
    }
    if (r.state != RunState::kDone && log.find("error") != std::string::npos)
      r.state = RunState::kFailed;
  }
  return r;
}

std::vector<RunStatus> ReadExperimentStatus(const std::string& dir) {
  std::vector<RunStatus> runs;
  std::error_code ec;
  fs::path root(dir);
  if (!fs::is_directory(root / "runs", ec)) {
    if (fs::is_directory(root / "experiment" / "runs", ec))
      root /= "experiment";  // main.sh's layout
    else
      return runs;
  }
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(root / "runs", ec))
    if (e.is_directory()) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  for (const auto& d : dirs) {
    RunStatus r = ReadRunStatus(d.string());
    if (fs::exists(d / "done")) r.state = RunState::kDone;
    runs.push_back(std::move(r));
  }
  return runs;
}

std::vector<std::string> RunLines(const RunStatus& r, int cols) {
  std::vector<std::string> out;
  out.push_back("run " + r.dir + "   " + RunStateName(r.state) +
                (r.formula.empty() ? "" : "   " + r.formula) +
                (r.env.empty() ? "" : "   " + r.env) +
                (r.preset.empty() ? "" : "   preset " + r.preset));
  const long long steps = r.env_steps();
  // A run ends its last episode past the budget: at most 100 %.
  const double frac =
      r.total_steps > 0 ? std::min(1.0, static_cast<double>(steps) / r.total_steps) : 0;
  const double rate = r.rate();
  std::string eta =
      r.state == RunState::kDone ? "done"
      : rate > 0 && r.total_steps > 0
          ? "ETA " + Duration(static_cast<double>(std::max(0LL, r.total_steps - steps)) / rate)
          : "ETA ?";
  out.push_back("progress " + Bar(frac, std::max(10, std::min(40, cols - 70))) + " " +
                Fmt("%3.0f%%", 100 * frac) + "  " + Thousands(steps) + " / " +
                (r.total_steps > 0 ? Thousands(r.total_steps) : std::string("?")) +
                " env steps   " + (rate > 0 ? Thousands(std::llround(rate)) + " steps/s   " : "") +
                eta);
  if (r.rows.empty()) {
    out.push_back("no evaluation yet");
    return out;
  }
  const learn::ProgressRow& last = r.rows.back();
  out.push_back("last evaluation at " + Thousands(last.env_steps) + " steps: success " +
                Fmt("%.0f %%", 100 * last.eval.success_rate) + ", steps to finish " +
                Fmt("%.1f", last.eval.steps_to_finish_mean) + ", robustness " +
                Fmt("%.3f", last.eval.robustness_mean) + " +- " +
                Fmt("%.3f", last.eval.robustness_std));
  std::vector<double> success, rho;
  double best = 0;
  for (const auto& row : r.rows) {
    success.push_back(row.eval.success_rate);
    rho.push_back(row.eval.robustness_mean);
    best = std::max(best, row.eval.success_rate);
  }
  const int width = std::max(10, cols - 16);
  out.push_back("success     " + media::Sparkline(success, width) + "  best " +
                Fmt("%.0f %%", 100 * best));
  out.push_back("robustness  " + media::Sparkline(rho, width) + "  " +
                Fmt("%.3f", *std::min_element(rho.begin(), rho.end())) + " .. " +
                Fmt("%.3f", *std::max_element(rho.begin(), rho.end())));
  out.push_back("losses      critic " + Fmt("%.4g", last.losses.critic) + "   actor " +
                Fmt("%.4g", last.losses.actor) + "   bc " + Fmt("%.4g", last.losses.bc) +
                "   updates " + Thousands(last.updates) + "   episodes " +
                Thousands(last.episodes));
  return out;
}

std::vector<std::string> ExperimentLines(const std::vector<RunStatus>& runs) {
  std::vector<std::string> out;
  long long steps = 0, total = 0;
  double rate = 0;
  int counts[5] = {0, 0, 0, 0, 0};
  size_t name_w = 4;
  for (const auto& r : runs) name_w = std::max(name_w, r.name.size());
  for (const auto& r : runs) {
    ++counts[static_cast<int>(r.state)];
    total += r.total_steps;
    steps += r.state == RunState::kDone ? std::max(r.env_steps(), r.total_steps) : r.env_steps();
    if (r.state == RunState::kRunning) rate += r.rate();
  }
  const double frac = total > 0 ? std::min(1.0, static_cast<double>(steps) / total) : 0;
  out.push_back("experiment: " + std::to_string(runs.size()) + " runs   " +
                std::to_string(counts[4]) + " done, " + std::to_string(counts[1]) + " running, " +
                std::to_string(counts[0]) + " queued, " + std::to_string(counts[2]) + " stopped, " +
                std::to_string(counts[3]) + " failed");
  out.push_back("progress " + Bar(frac, 30) + " " + Fmt("%3.0f%%", 100 * frac) +
                " of the runs begun" +
                (rate > 0 && total > steps
                     ? "   ETA of these " + Duration(static_cast<double>(total - steps) / rate)
                     : ""));
  std::string head = "run";
  head.resize(name_w + 2, ' ');
  out.push_back(head + "state     steps              success  steps  robustness");
  for (const auto& r : runs) {
    std::string line = r.name;
    line.resize(name_w + 2, ' ');
    std::string state = RunStateName(r.state);
    state.resize(10, ' ');
    std::string prog = Thousands(r.env_steps()) + " / " +
                       (r.total_steps > 0 ? Thousands(r.total_steps) : std::string("?"));
    prog.resize(19, ' ');
    line += state + prog;
    if (!r.rows.empty()) {
      const auto& e = r.rows.back().eval;
      line += Fmt("%5.0f %%", 100 * e.success_rate) + Fmt("  %5.1f", e.steps_to_finish_mean) +
              Fmt("  %.3f", e.robustness_mean);
    }
    out.push_back(line);
  }
  return out;
}

namespace {

// A run being set up (its trainer holds the lock while it makes its
// demonstrations, before config.yaml): waits for it to start training.
// False when there is nothing more to show (--once, or interrupted).
bool WaitForSetup(const WatchArgs& a, const std::function<bool()>& is_run) {
  const std::string lock = (fs::path(a.dir) / ".lock").string();
  std::string holder = LockHolder(lock);
  if (holder.empty())
    throw InputError("error: " + base::Printable(a.dir) +
                     " is neither a run directory (config.yaml, progress.csv) nor an experiment "
                     "(runs/)");
  const std::string waiting = base::Printable(a.dir) + " is being set up by " +
                              (holder == "?" ? std::string("another process") : "pid " + holder) +
                              " (making its demonstrations)";
  if (a.once) {
    base::Out() << waiting << "\n";
    return false;
  }
  base::Note() << waiting << ": waiting for it to start training (q or Ctrl-C stops)\n";
  media::InstallInterruptHandler();
  while (!is_run()) {
    if (media::Interrupted()) return false;
    if (LockHolder(lock).empty() && !is_run())
      throw InputError("error: the run in " + base::Printable(a.dir) +
                       " stopped before it started training (its lock is free and it has no "
                       "config.yaml)");
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(a.interval * 1000)));
  }
  return true;
}

// The dashboard's lines: the experiment's runs and its most advanced run,
// or the run; `video`: the newest evaluation video of the run shown.
std::vector<std::string> DashboardLines(const std::string& dir, bool experiment, int cols,
                                        std::string* video) {
  std::vector<std::string> lines;
  if (experiment) {
    std::vector<RunStatus> runs = ReadExperimentStatus(dir);
    lines = ExperimentLines(runs);
    // The most advanced running run (else the last with progress) in detail.
    const RunStatus* focus = nullptr;
    for (const auto& r : runs)
      if (!r.rows.empty() && (focus == nullptr || r.state == RunState::kRunning)) focus = &r;
    if (focus != nullptr) {
      lines.push_back("");
      for (const auto& l : RunLines(*focus, cols)) lines.push_back(l);
      *video = focus->latest_video;
    }
  } else {
    RunStatus r = ReadRunStatus(dir);
    lines = RunLines(r, cols);
    *video = r.latest_video;
  }
  return lines;
}

}  // namespace

void RunWatch(const WatchArgs& a) {
  std::error_code ec;
  if (!fs::is_directory(a.dir, ec))
    throw InputError("error: " + base::Printable(a.dir) +
                     " is not a directory (expected a run or an experiment)");
  const bool experiment = !ReadExperimentStatus(a.dir).empty();
  auto is_run = [&] {
    return fs::exists(fs::path(a.dir) / "config.yaml") ||
           fs::exists(fs::path(a.dir) / "progress.csv");
  };
  if (!experiment && !is_run() && !WaitForSetup(a, is_run)) return;
  media::TermView view;
  try {
    view = media::ParseView(a.view, media::ProcessEnvironment());
  } catch (const media::MediaError& e) {
    throw InputError(std::string("error: ") + e.what());
  }
  std::unique_ptr<media::Terminal> terminal;
  if (!a.once) terminal = OpenTerminal("watch", "--once prints one screen without one");
  media::TerminalImage encoder(view);
  std::string shown_video;
  render::Image frame;
  auto screen = [&]() {
    media::TermSize size = ScreenSize(terminal.get());
    std::string video;
    std::vector<std::string> lines = DashboardLines(a.dir, experiment, size.cols, &video);
    if (!video.empty()) lines.push_back("frame       " + video);
    lines.push_back(a.once ? "" : "q quits   (read-only: refreshes when progress.csv grows)");
    std::string out = media::CursorHome();
    if (a.once) out.clear();
    for (const auto& l : lines)
      out += FitColumns(l, size.cols) + (a.once ? "" : media::ClearToEndOfLine()) + "\r\n";
    if (video != shown_video) {
      frame = media::LastVideoFrame(video);
      shown_video = video;
    }
    const int rows_left = size.rows - static_cast<int>(lines.size()) - 1;
    if (frame.width > 0 && view != media::TermView::kNone && rows_left >= 4) {
      int cw = 10, ch = 20;
      if (size.width_px > 0) cw = size.width_px / size.cols, ch = size.height_px / size.rows;
      if (view == media::TermView::kKitty) out += "\x1b_Ga=d,d=A\x1b\\";
      out += encoder.Encode(frame, size.cols, rows_left, cw, ch);
    }
    if (!a.once) out += "\x1b[J";  // clear below
    return out;
  };
  if (a.once) {
    base::Out() << screen();
    return;
  }
  terminal->Write(media::ClearScreen());
  std::string progress = (fs::path(a.dir) / "progress.csv").string();
  uintmax_t seen_size = static_cast<uintmax_t>(-1);
  auto last_draw = std::chrono::steady_clock::now() - std::chrono::hours(1);
  for (;;) {
    // Redraw when anything grew (a run's progress.csv, or for an
    // experiment every few seconds), on a resize, and at least every 5 s.
    uintmax_t size = 0;
    if (experiment) {
      for (const auto& e : fs::recursive_directory_iterator(a.dir, ec))
        if (e.path().filename() == "progress.csv") size += e.file_size(ec);
    } else {
      size = fs::file_size(progress, ec);
      if (ec) size = 0;
    }
    const auto now = std::chrono::steady_clock::now();
    if (size != seen_size || terminal->TakeResize() || now - last_draw > std::chrono::seconds(5)) {
      terminal->Write(screen());
      seen_size = size;
      last_draw = now;
    }
    bool quit = media::Interrupted();
    for (const auto& k : terminal->ReadKeys(static_cast<int>(a.interval * 1000)))
      if (k == "q" || k == "ctrl-c" || k == "escape") quit = true;
    if (quit) break;
  }
  terminal->Restore();
}

}  // namespace agrl::live
