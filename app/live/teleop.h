#pragma once
// `agrl teleop`: a person drives the robot's gripper from the keyboard of a
// terminal and records demonstrations of a task. A session is a pure
// function of its key log (control step, key name): the interactive run
// paces the steps to wall time and reads the keys from the terminal; a key
// log replays them without one and writes the same file, bit for bit.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/task/task.h"
#include "fsa/automaton.h"
#include "media/media.h"
#include "sim/demo_file.h"
#include "sim/jog.h"
#include "sim/world.h"

namespace agrl::live {

/// One line of a key log: the key pressed before control step `step`.
struct KeyEvent {
  long step = 0;
  std::string key;
};

/// The header values a key log records (# name value).
/// The most control steps of one demonstration (--max-steps, # max-steps):
/// 100000, 83 minutes at 20 Hz.
inline constexpr int kMaxTeleopSteps = 100000;
/// The latest control step a key log may name: 10^7 (almost six days of a
/// session at 20 Hz); a later one is refused rather than stepped towards.
inline constexpr long kMaxKeyLogStep = 10000000;

struct KeyLogHeader {
  uint64_t seed = 0;
  int max_steps = 600;
  double jog = 0.2;
};

/// The key names a session understands: w s a d r f space plus minus enter
/// backspace n u q (and ctrl-c, which quits like q).
bool IsTeleopKey(const std::string& key);
/// Reads a key log: `# name value` comments (seed, max-steps, jog),
/// `STEP KEY` lines with non-decreasing steps. InputError with file:line.
std::vector<KeyEvent> ReadKeyLog(const std::string& path, KeyLogHeader* header);

/// A teleoperation session over a world and its task's automaton.
class TeleopSession {
 public:
  enum class Mode {
    kWaiting,    ///< a new scene; the first motion key starts the recording
    kRecording,  ///< the world steps at the control rate with the jog velocity
    kStopped,    ///< max steps or the table ended it: Enter keeps, Backspace discards
    kConfirm,    ///< Enter found it unsatisfied: Enter again keeps it anyway
  };

  /// `file`: the demonstrations already kept (empty, or the file --append
  /// adds to); scene k of the session is reset with seed + k.
  TeleopSession(const task::Task& task, sim::World& world, const fsa::Automaton& automaton,
                sim::DemoFile file, const KeyLogHeader& header);

  /// Applies a key before the next control step. Returns true when the kept
  /// demonstrations changed (the caller writes the file).
  bool Key(const std::string& key);
  /// One control step: the world moves when recording.
  void Tick();

  bool quit() const { return quit_; }
  Mode mode() const { return mode_; }
  const sim::DemoFile& file() const { return file_; }
  int kept_this_session() const { return kept_; }
  int scene_index() const { return scene_; }
  int recorded_steps() const { return static_cast<int>(actions_.size()); }
  double jog_speed() const { return jog_speed_; }
  const Eigen::Vector3d& jog_direction() const { return direction_; }
  /// The last thing worth telling the person (a verdict, an undo, ...).
  const std::string& message() const { return message_; }
  /// The overlay for the current state (q, D_q, reward, robustness so far).
  media::StepInfo Info() const;
  /// "satisfied (qf after 57 steps)" or "not satisfied: ended in q2, which
  /// needs blue" for the recording so far.
  std::string Verdict() const;
  const sim::World& world() const { return world_; }
  const fsa::Automaton& automaton() const { return automaton_; }
  /// The features of the current state (world().feature_names()).
  const std::vector<double>& features_now() const { return features_.back(); }
  /// What D_q of the automaton state `q` needs next, for the status line:
  /// "q1 needs green; green 0.231 m away" (the nearest region its guard's
  /// positive literals are about, and the tip's distance to it), or
  /// "qf: done" / "q3: a trap, the task cannot be done from here".
  std::string Needs(int q) const;

 private:
  void NewScene(int index);
  void Record();
  bool KeepCurrent();
  /// Zero jog from here on: the joints hold the angles they have now, and
  /// the next motion's null-space term drifts towards them (never home).
  void Stop();

  const task::Task& task_;
  sim::World& world_;
  const fsa::Automaton& automaton_;
  sim::DemoFile file_;
  KeyLogHeader header_;
  sim::TipJog jog_;
  Mode mode_ = Mode::kWaiting;
  bool quit_ = false, ended_ = false;
  int scene_ = 0, kept_ = 0, initial_demos_ = 0;
  double jog_speed_;
  Eigen::Vector3d direction_ = Eigen::Vector3d::Zero();
  std::vector<double> hold_;  ///< the actuated joints' angles at the last stop
  std::string message_;
  std::vector<std::vector<double>> obs_, actions_, states_, features_;
  std::vector<double> act_;
};

struct TeleopArgs {
  std::string task, env, out;
  std::string keys;  ///< replay this key log instead of reading a terminal
  bool append = false;
  uint64_t seed = 0;
  int max_steps = 600;
  double jog = 0.2;    ///< m/s, the starting jog speed
  double speed = 1.0;  ///< wall-time factor: 0.5 is slow motion
  std::string view = "auto";
  bool view_given = false;  ///< --view was on the command line
};
/// `agrl teleop`.
void RunTeleop(const TeleopArgs& args);

/// The key log written beside a demo file: human.h5 -> human.keys (then
/// human-2.keys, ... when that exists).
std::string KeyLogPathFor(const std::string& out);

}  // namespace agrl::live
