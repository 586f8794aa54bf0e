// agrl teleop: keyboard jog of the gripper, demonstrations checked with the
// task's automaton and written atomically after every one kept; a key log
// beside them that replays the session bit for bit.

#include "app/live/teleop.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <thread>

#include "app/live/terminal_view.h"
#include "app/task/io.h"
#include "app/task/recording.h"
#include "app/task/scene_file.h"
#include "app/task/worlds.h"
#include "base/printable.h"
#include "base/report.h"
#include "fsa/robustness.h"
#include "media/terminal.h"

namespace agrl::live {

using task::AnnotateDemo;
using task::AnnotateLastStep;
using task::CheckWritable;
using task::InputError;
using task::LoadTaskWorld;
using task::NewDemoFile;
using task::ReadFile;
using task::RegionOfAtom;
using task::RowsMatrix;
using task::Satisfies;
using task::SceneIdentity;
using task::TakeOutputLock;
using task::Task;
using task::TaskWorld;

namespace {

const std::vector<std::string>& TeleopKeys() {
  static const std::vector<std::string> keys = {"w",         "s",     "a",    "d",     "r",
                                                "f",         "space", "plus", "minus", "enter",
                                                "backspace", "n",     "u",    "q",     "ctrl-c"};
  return keys;
}

// The jog direction of a motion key (world frame; +x points away from a
// robot that faces the table along +x), or none.
bool MotionOf(const std::string& key, Eigen::Vector3d* d) {
  if (key == "w")
    *d = Eigen::Vector3d::UnitX();
  else if (key == "s")
    *d = -Eigen::Vector3d::UnitX();
  else if (key == "a")
    *d = Eigen::Vector3d::UnitY();
  else if (key == "d")
    *d = -Eigen::Vector3d::UnitY();
  else if (key == "r")
    *d = Eigen::Vector3d::UnitZ();
  else if (key == "f")
    *d = -Eigen::Vector3d::UnitZ();
  else if (key == "space")
    *d = Eigen::Vector3d::Zero();
  else
    return false;
  return true;
}

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

Eigen::MatrixXd ToMatrix(const std::vector<std::vector<double>>& rows) {
  return RowsMatrix(rows, rows.empty() ? 0 : static_cast<int>(rows[0].size()));
}

}  // namespace

bool IsTeleopKey(const std::string& key) {
  const auto& k = TeleopKeys();
  return std::find(k.begin(), k.end(), key) != k.end();
}

namespace {

// What is not a number at all: a header value ('# seed many' is not a
// number) or a step (the line's form is said).
[[noreturn]] unsigned long long NotANumber(const std::string& where, const std::string& what,
                                           const std::string& text) {
  if (what.rfind("# ", 0) == 0)
    throw InputError(where + "'" + what + " " + base::Printable(text, 60) + "' is not a number");
  throw InputError(where + "'" + base::Printable(text, 60) +
                   "' is not a control step; expected 'STEP KEY', e.g. '37 w'");
}

// A whole number of the key log in [lo, hi]; InputError at `where` saying the
// range in plain figures otherwise.
unsigned long long KeyLogNumber(const std::string& where, const std::string& what,
                                const std::string& text, unsigned long long lo,
                                unsigned long long hi) {
  unsigned long long v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  const std::string range = std::to_string(lo) + " to " + std::to_string(hi);
  if (text.empty() || ptr != end) {
    char* dend = nullptr;
    const double d = std::strtod(text.c_str(), &dend);
    const bool number = !text.empty() && dend == text.c_str() + text.size() && !std::isnan(d);
    if (!number) return NotANumber(where, what, text);
    throw InputError(where + what + " '" + base::Printable(text) + "' " +
                     (d == std::floor(d) ? "is out of range" : "is not a whole number") +
                     ": expected " + range);
  }
  if (ec == std::errc::result_out_of_range || v < lo || v > hi)
    throw InputError(where + what + " " + base::Printable(text) + " is out of range: expected " +
                     range);
  return v;
}

}  // namespace

std::vector<KeyEvent> ReadKeyLog(const std::string& path, KeyLogHeader* header) {
  std::string text;
  try {
    text = ReadFile(path);
  } catch (const InputError& e) {
    throw InputError(std::string("error: ") + e.what() + " (the key log)");
  }
  std::istringstream in(text);
  std::vector<KeyEvent> events;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string where = base::Printable(path) + ":" + std::to_string(n) + ": error: ";
    size_t start = line.find_first_not_of(" \t\r");
    if (start == std::string::npos) continue;
    if (line[start] == '#') {
      std::istringstream ss(line.substr(start + 1));
      std::string name, value;
      ss >> name >> value;
      if (name == "seed") {
        header->seed = KeyLogNumber(where, "# seed", value, 0, ~0ULL);
      } else if (name == "max-steps") {
        header->max_steps = static_cast<int>(KeyLogNumber(
            where, "# max-steps", value, 1, static_cast<unsigned long long>(kMaxTeleopSteps)));
      } else if (name == "jog") {
        char* end = nullptr;
        const double jog = std::strtod(value.c_str(), &end);
        if (value.empty() || end != value.c_str() + value.size() || !(jog >= 0.02 && jog <= 1.0))
          throw InputError(where + "# jog '" + base::Printable(value) +
                           "': expected a jog speed from 0.02 to 1 (m/s)");
        header->jog = jog;
      }
      continue;
    }
    std::istringstream ss(line);
    std::string step_text, key, extra;
    ss >> step_text >> key >> extra;
    const long step = static_cast<long>(KeyLogNumber(
        where, "the control step", step_text, 0, static_cast<unsigned long long>(kMaxKeyLogStep)));
    if (key.empty() || !extra.empty())
      throw InputError(where + "expected 'STEP KEY', e.g. '37 w', got '" + base::Printable(line) +
                       "'");
    if (!IsTeleopKey(key)) {
      std::string list;
      for (const auto& k : TeleopKeys()) list += (list.empty() ? "" : ", ") + k;
      throw InputError(where + "'" + base::Printable(key, 40) +
                       "' is not a teleop key; expected one of " + list);
    }
    if (!events.empty() && step < events.back().step)
      throw InputError(where + "step " + std::to_string(step) + " comes after step " +
                       std::to_string(events.back().step) + "; steps must not decrease");
    events.push_back({step, key});
  }
  return events;
}

std::string KeyLogPathFor(const std::string& out) {
  namespace fs = std::filesystem;
  fs::path p(out);
  fs::path stem = p.parent_path() / p.stem();
  // A name nothing holds, not even a dangling link.
  auto taken = [](const std::string& name) {
    std::error_code ec;
    return fs::exists(fs::symlink_status(name, ec));
  };
  std::string first = stem.string() + ".keys";
  if (!taken(first)) return first;
  for (int k = 2;; ++k) {
    std::string next = stem.string() + "-" + std::to_string(k) + ".keys";
    if (!taken(next)) return next;
  }
}

// ---------------------------------------------------------------------------

TeleopSession::TeleopSession(const Task& task, sim::World& world, const fsa::Automaton& automaton,
                             sim::DemoFile file, const KeyLogHeader& header)
    : task_(task),
      world_(world),
      automaton_(automaton),
      file_(std::move(file)),
      header_(header),
      jog_(world, 0.05, 4.0),  // the scripted demonstrator's damping and gain
      jog_speed_(header.jog) {
  initial_demos_ = static_cast<int>(file_.demos.size());
  act_.resize(static_cast<size_t>(world.action_size()));
  NewScene(0);
}

void TeleopSession::NewScene(int index) {
  scene_ = index;
  world_.Reset(header_.seed + static_cast<uint64_t>(index));
  obs_.clear();
  actions_.clear();
  states_.clear();
  features_.clear();
  Record();
  mode_ = Mode::kWaiting;
  ended_ = false;
  Stop();
}

void TeleopSession::Stop() {
  direction_.setZero();
  hold_ = jog_.Joints(world_);
  jog_.SetPosture(hold_);
}

void TeleopSession::Record() {
  std::vector<double> o(static_cast<size_t>(world_.observation_size())),
      f(world_.feature_names().size());
  world_.Observe(o.data());
  world_.Features(f.data());
  obs_.push_back(std::move(o));
  features_.push_back(std::move(f));
  states_.push_back(world_.SaveState());
}

std::string TeleopSession::Verdict() const {
  Eigen::MatrixXd feats = ToMatrix(features_);
  const int q = AnnotateLastStep(automaton_, task_.formula(), world_.feature_names(), feats).q;
  const auto& s = automaton_.states()[static_cast<size_t>(q)];
  if (Satisfies(task_.formula(), world_.feature_names(), feats))
    return "satisfied (" + s.name + " after " + std::to_string(recorded_steps()) + " steps)";
  if (s.trap) return "not satisfied: ended in " + s.name + ", from which the task cannot be done";
  return "not satisfied: ended in " + s.name + ", which needs " +
         automaton_.GuardText(s.reward_guard);
}

bool TeleopSession::KeepCurrent() {
  sim::DemoRecord d;
  d.observations = ToMatrix(obs_);
  d.actions = ToMatrix(actions_);
  d.states = ToMatrix(states_);
  d.features = ToMatrix(features_);
  AnnotateDemo(automaton_, world_.feature_names(), &d);
  file_.demos.push_back(std::move(d));
  ++kept_;
  message_ = "kept demonstration " + std::to_string(file_.demos.size()) + " (" +
             std::to_string(recorded_steps()) + " steps, " + Verdict() + ")";
  NewScene(scene_ + 1);
  return true;
}

bool TeleopSession::Key(const std::string& key) {
  Eigen::Vector3d d;
  if (key == "q" || key == "ctrl-c") {
    quit_ = true;
    return false;
  }
  if (MotionOf(key, &d)) {
    if (d.isZero()) {
      if (!direction_.isZero()) Stop();
    } else {
      direction_ = d;
    }
    if (mode_ == Mode::kWaiting && key != "space") mode_ = Mode::kRecording;
    if (mode_ == Mode::kConfirm && !ended_) mode_ = Mode::kRecording;  // keep going
    return false;
  }
  if (key == "plus" || key == "minus") {
    jog_speed_ = std::clamp(key == "plus" ? jog_speed_ * 1.25 : jog_speed_ / 1.25, 0.02, 1.0);
    return false;
  }
  if (key == "enter") {
    if (mode_ == Mode::kWaiting || actions_.empty()) {
      message_ = "nothing recorded yet: a motion key starts the recording";
      return false;
    }
    if (mode_ == Mode::kConfirm) return KeepCurrent();  // kept although unsatisfied
    if (Satisfies(task_.formula(), world_.feature_names(), ToMatrix(features_)))
      return KeepCurrent();
    message_ = Verdict() + ". Enter keeps it anyway, Backspace discards it";
    mode_ = Mode::kConfirm;
    Stop();
    return false;
  }
  if (key == "backspace") {
    if (!actions_.empty()) message_ = "discarded (" + std::to_string(recorded_steps()) + " steps)";
    NewScene(scene_);  // the same scene again
    return false;
  }
  if (key == "n") {
    if (!actions_.empty())
      message_ = "discarded; a new scene";
    else
      message_ = "a new scene";
    NewScene(scene_ + 1);
    return false;
  }
  if (key == "u") {
    if (static_cast<int>(file_.demos.size()) <= initial_demos_) {
      message_ = "nothing to undo: no demonstration kept in this session";
      return false;
    }
    file_.demos.pop_back();
    --kept_;
    message_ =
        "removed the last kept demonstration (" + std::to_string(file_.demos.size()) + " left)";
    return true;
  }
  return false;
}

void TeleopSession::Tick() {
  if (mode_ != Mode::kRecording) return;
  if (direction_.isZero())
    jog_.Hold(world_, hold_, act_.data());
  else
    jog_.Action(world_, direction_ * jog_speed_, act_.data());
  actions_.push_back(act_);
  sim::StepResult r = world_.Step(act_.data());
  Record();
  if (r.terminated || recorded_steps() >= header_.max_steps) {
    mode_ = Mode::kStopped;
    ended_ = true;
    Stop();
    message_ = std::string(r.terminated
                               ? "the gripper touched the table"
                               : "max steps (" + std::to_string(header_.max_steps) + ") reached") +
               ": " + Verdict() + ". Enter keeps it, Backspace discards it";
  }
}

std::string TeleopSession::Needs(int q) const {
  const fsa::AutomatonState& st = automaton_.states()[static_cast<size_t>(q)];
  if (st.accepting) return st.name + ": done";
  if (st.trap) return st.name + ": a trap, the task cannot be done from here";
  std::string out = st.name + " needs " + automaton_.GuardText(st.reward_guard);
  // The nearest region that a positive literal of D_q is about.
  const std::vector<std::string>& names = world_.feature_names();
  const std::vector<double>& f = features_now();
  double best = std::numeric_limits<double>::infinity();
  std::string nearest;
  for (const fsa::Cube& c : st.reward_guard)
    for (size_t i = 0; i < automaton_.atoms().size(); ++i) {
      const uint64_t bit = uint64_t{1} << i;
      if (!(c.care & bit) || !(c.value & bit)) continue;
      const int r = RegionOfAtom(automaton_.atoms()[i], world_.scene());
      if (r < 0) continue;
      const std::string& region = world_.scene().regions[static_cast<size_t>(r)].name;
      const auto it = std::find(names.begin(), names.end(), "dist_" + region);
      if (it == names.end()) continue;
      const double dist = f[static_cast<size_t>(it - names.begin())];
      if (dist < best) best = dist, nearest = region;
    }
  if (!nearest.empty()) out += "; " + nearest + " " + Fixed(best, 3) + " m away";
  return out;
}

media::StepInfo TeleopSession::Info() const {
  // Each frame: the last step only, O(n) (the whole prefix table would be
  // O(n^2) per frame).
  media::StepInfo info =
      AnnotateLastStep(automaton_, task_.formula(), world_.feature_names(), ToMatrix(features_));
  const bool rec = mode_ == Mode::kRecording;
  info.caption = std::string(rec ? "\xe2\x97\x8f REC  " : "") + "teleop   scene " +
                 std::to_string(scene_) + "   kept " + std::to_string(file_.demos.size()) +
                 "   jog " + Fixed(jog_speed_, 2) + " m/s";
  return info;
}

// ---------------------------------------------------------------------------

namespace {

const char* kHelp =
    "w/s x  a/d y  r/f z  space stop  +/- speed  Enter keep  Backspace discard  n new  u undo  q "
    "quit";

std::string ModeText(TeleopSession::Mode m) {
  switch (m) {
    case TeleopSession::Mode::kWaiting:
      return "ready: a motion key starts recording";
    case TeleopSession::Mode::kRecording:
      return "recording";
    case TeleopSession::Mode::kStopped:
      return "stopped";
    case TeleopSession::Mode::kConfirm:
      return "not satisfied";
  }
  return "";
}

// The text under the frame; `info` is s.Info(), computed once per frame.
std::vector<std::string> StatusLines(const TeleopSession& s, const media::StepInfo& info) {
  const Eigen::Vector3d& d = s.jog_direction();
  std::string dir = "stop";
  for (int k = 0; k < 3; ++k)
    if (d[k] != 0) dir = std::string(d[k] > 0 ? "+" : "-") + "xyz"[k];
  std::string l1 = ModeText(s.mode()) + "   step " + std::to_string(s.recorded_steps()) + "   " +
                   s.Needs(info.q) + "   robustness " + Fixed(info.robustness, 3) + "   jog " +
                   dir + " " + Fixed(s.jog_speed(), 2) + " m/s   kept " +
                   std::to_string(s.file().demos.size());
  return {l1, s.message(), kHelp};
}

sim::DemoFile OpenOutput(const TeleopArgs& a, const Task& task, const sim::World& world) {
  namespace fs = std::filesystem;
  sim::DemoFile fresh = NewDemoFile(task, world, a.out);
  if (!a.append) {
    if (fs::exists(a.out))
      throw InputError("error: " + base::Printable(a.out) +
                       " exists; --append adds to it, or choose another --out (teleop never "
                       "overwrites recorded demonstrations)");
    return fresh;
  }
  if (!fs::exists(a.out)) return fresh;  // --append to nothing: a new file
  sim::DemoFile old;
  try {
    old = sim::ReadDemoFile(a.out);
  } catch (const sim::DemoFileError& e) {
    throw InputError(std::string(e.what()) + " (--append needs a demo file agrl wrote)");
  }
  if (old.formula != fresh.formula)
    throw InputError("error: --append: " + base::Printable(a.out) + " holds demonstrations of '" +
                     old.formula + "', this task is '" + fresh.formula + "'");
  if (old.predicates != fresh.predicates)
    throw InputError("error: --append: " + base::Printable(a.out) +
                     " holds demonstrations of other predicates (" + old.predicates +
                     "); this task's are " + fresh.predicates);
  if (old.env != fresh.env || SceneIdentity(old.scene) != SceneIdentity(fresh.scene))
    throw InputError("error: --append: " + base::Printable(a.out) +
                     " was recorded in another scene or with another robot (its recorded scene, "
                     "robot file hash included, differs from this task's)");
  return old;
}

}  // namespace

namespace {

// The key log of a live session, beside --out: made by agrl, exclusively
// and not through a link, then appended to; its header says how to replay
// it. Returns its path.
std::string OpenKeyLog(const TeleopArgs& a, const KeyLogHeader& header, std::ofstream* log) {
  const std::string log_path = KeyLogPathFor(a.out);
  // Created by agrl, exclusively and not through a link, then appended to.
  const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError("error: cannot write the key log " + base::Printable(log_path) + ": " +
                     std::strerror(errno));
  close(fd);
  log->open(log_path, std::ios::app);
  if (!*log) throw InputError("error: cannot write the key log " + base::Printable(log_path));
  *log << "# agrl teleop key log: one line per key press, 'STEP KEY' (the control step it "
          "came before)\n# task "
       << base::Printable(a.task) << "\n# out " << base::Printable(a.out) << "\n# seed "
       << header.seed << "\n# max-steps " << header.max_steps << "\n# jog " << header.jog << "\n";
  log->flush();
  return log_path;
}

// A key log replayed without a terminal: the keys at their steps, as fast
// as the world steps (drawn to stdout with a --view).
void ReplayKeys(TeleopSession& session, const std::vector<KeyEvent>& events, media::TermView view,
                const sim::World& world, const fsa::Automaton& automaton,
                const std::function<void()>& write_file) {
  std::unique_ptr<TerminalView> screen;
  if (view != media::TermView::kNone)
    screen = std::make_unique<TerminalView>(view, nullptr, world, automaton);
  size_t next = 0;
  for (long step = 0; !session.quit() && next < events.size(); ++step) {
    while (next < events.size() && events[next].step == step && !session.quit())
      if (session.Key(events[next++].key)) write_file();
    if (session.quit()) break;
    session.Tick();
    if (screen) {
      const media::StepInfo info = session.Info();
      screen->Draw(session.world(), info, StatusLines(session, info));
    }
  }
}

// A live session at the terminal: keys until each step's deadline, the
// step, a frame when there is time; every key goes to the key log.
void TeleopLive(const TeleopArgs& a, TeleopSession& session, sim::World& world,
                const fsa::Automaton& automaton, media::TermView view, std::ofstream* log,
                const std::function<void()>& write_file) {
  std::unique_ptr<media::Terminal> term =
      OpenTerminal("teleop", "--keys FILE replays a key log without one");
  media::Terminal& terminal = *term;
  TerminalView screen(view, &terminal, world, automaton);
  const double period = world.control_period() / std::max(a.speed, 1e-3);
  using Clock = std::chrono::steady_clock;
  auto deadline = Clock::now();
  for (long step = 0; !session.quit(); ++step) {
    // Keys until this step's deadline, then the step, then a frame if
    // there is time for one before the next deadline.
    for (;;) {
      auto now = Clock::now();
      int wait = static_cast<int>(
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now).count());
      std::vector<media::Key> keys = terminal.ReadKeys(std::max(0, wait));
      bool pressed = false;
      for (const auto& k : keys) {
        if (k == "ctrl-z") {
          terminal.Suspend();  // back at the shell until fg; the robot waits
          deadline = Clock::now();
          continue;
        }
        if (!IsTeleopKey(k)) continue;
        *log << step << " " << k << "\n";
        log->flush();
        pressed = true;
        if (session.Key(k)) write_file();
        if (session.quit()) break;
      }
      if (session.quit() || media::Interrupted() || Clock::now() >= deadline) break;
      // Show a key's effect at once when a frame fits before the next
      // step (the world has not moved: the status and the overlay have).
      const auto frame_time = std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double, std::milli>(screen.draw_ms()));
      if (pressed && Clock::now() + frame_time < deadline) {
        const media::StepInfo info = session.Info();
        screen.Draw(session.world(), info, StatusLines(session, info));
      }
    }
    if (session.quit() || media::Interrupted()) break;
    session.Tick();
    deadline += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
    // Stopped (SIGTSTP) or starved for half a second: go on from now
    // rather than run the missed steps back to back.
    if (Clock::now() - deadline > std::chrono::milliseconds(500)) deadline = Clock::now();
    if (Clock::now() < deadline || screen.frames() == 0 || terminal.TakeResize() ||
        screen.ShouldCatchUp()) {
      const media::StepInfo info = session.Info();
      screen.Draw(session.world(), info, StatusLines(session, info));
    } else
      screen.Skip();
  }
  terminal.Restore();
  if (log->is_open()) *log << "# end\n";
}

}  // namespace

void RunTeleop(const TeleopArgs& a) {
  const bool replay = !a.keys.empty();
  KeyLogHeader header{a.seed, a.max_steps, a.jog};
  std::vector<KeyEvent> events;
  if (replay) events = ReadKeyLog(a.keys, &header);  // the log's seed, max steps and jog
  if (header.max_steps < 1) throw InputError("error: --max-steps must be at least 1");
  CheckWritable(a.out);
  // One writer per demo file: a second teleop (or --append) on the same
  // --out is refused while this one runs.
  TakeOutputLock(a.out + ".lock", a.out);
  TaskWorld tw = LoadTaskWorld(a.task, a.env, 100000);
  fsa::Automaton automaton = fsa::Automaton::Build(tw.task.formula());
  sim::DemoFile file = OpenOutput(a, tw.task, *tw.world);
  const std::vector<std::string> env = media::ProcessEnvironment();
  media::TermView view;
  try {
    view = replay && !a.view_given ? media::TermView::kNone : media::ParseView(a.view, env);
  } catch (const media::MediaError& e) {
    throw InputError(std::string("error: ") + e.what());
  }
  TeleopSession session(tw.task, *tw.world, automaton, std::move(file), header);

  std::string log_path;
  std::ofstream log;
  if (!replay) log_path = OpenKeyLog(a, header, &log);
  auto write_file = [&] {
    try {
      if (session.file().demos.empty()) {
        std::remove(a.out.c_str());  // everything undone: no file rather than an empty one
      } else {
        sim::WriteDemoFile(a.out, session.file());
      }
    } catch (const sim::DemoFileError& e) {
      throw InputError(e);
    }
  };

  if (replay)
    ReplayKeys(session, events, view, *tw.world, automaton, write_file);
  else
    TeleopLive(a, session, *tw.world, automaton, view, &log, write_file);
  base::Out() << (session.kept_this_session() > 0
                      ? "kept " + std::to_string(session.kept_this_session()) +
                            " demonstrations in " + base::Printable(a.out) + " (" +
                            std::to_string(session.file().demos.size()) + " in all)"
                      : "kept no demonstrations; " + base::Printable(a.out) + " is unchanged")
              << (log_path.empty() ? "" : "\nkey log: " + log_path) << "\n";
  if (media::Interrupted())
    throw InputError("interrupted: the demonstrations kept so far are in " + a.out);
}

}  // namespace agrl::live
