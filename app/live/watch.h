#pragma once
// `agrl watch RUN_DIR|EXPERIMENT_DIR`: a live dashboard of a training run
// or of a whole experiment in the terminal. Read-only: it never writes in
// the directories it watches, and reads progress.csv up to its last
// complete line while `agrl train` appends to it.

#include <string>
#include <vector>

#include "learn/trainer.h"

namespace agrl::live {

/// Where a run is.
enum class RunState { kQueued, kRunning, kStopped, kFailed, kDone };
std::string RunStateName(RunState s);

/// One run as the dashboard shows it.
struct RunStatus {
  std::string dir, name;
  RunState state = RunState::kQueued;
  long long total_steps = 0;  ///< config.yaml's total_steps (0: not known yet)
  std::string formula, env, preset, method;
  std::vector<learn::ProgressRow> rows;  ///< progress.csv's complete lines
  std::string latest_video;              ///< the newest videos/*.mp4 ("" none)
  long long env_steps() const { return rows.empty() ? 0 : rows.back().env_steps; }
  /// Env steps per second of training time, from progress.csv (0: unknown).
  double rate() const;
};

/// Reads a run directory's state (InputError when it is not one).
RunStatus ReadRunStatus(const std::string& dir);
/// The runs of an experiment directory (runs/*), by name; empty when `dir`
/// is not an experiment.
std::vector<RunStatus> ReadExperimentStatus(const std::string& dir);

/// The dashboard's text lines for a run (its bar and sparklines fit `cols`) or an experiment.
std::vector<std::string> RunLines(const RunStatus& run, int cols);
std::vector<std::string> ExperimentLines(const std::vector<RunStatus>& runs);

struct WatchArgs {
  std::string dir;
  std::string view = "auto";  ///< how the latest evaluation frame is drawn
  bool once = false;          ///< print one screen to stdout and exit (no terminal needed)
  double interval = 0.5;      ///< s between looks at progress.csv
};
/// `agrl watch`.
void RunWatch(const WatchArgs& args);

}  // namespace agrl::live
