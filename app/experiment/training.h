#pragma once
// Training runs: `agrl train` and `agrl eval` as functions, and what
// `agrl experiment` and `agrl plot` read from run directories.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fsa/formula.h"
#include "learn/ddpg.h"
#include "learn/trainer.h"
#include "sim/scene.h"

namespace agrl::task {
struct TaskSetup;
}

namespace agrl::experiment {

/// The options of one training run (`agrl train`).
struct TrainArgs {
  std::string task, env, preset = "fast", demos, reward = "fsa", out, config, show_preset;
  bool no_demos = false, resume = false;
  long long steps = -1, end_after = 0, video_every = 0, stop_after = 0;
  uint64_t seed = 0;
  int n_demos = 0;  ///< 0: the preset's
};

/// Trains into a run directory: refuses one that holds a run unless
/// resuming, locks it, resolves the options (presets, --config), generates
/// demonstrations, writes config.yaml, progress.csv, checkpoints and videos.
/// InputError for bad input, interrupts and failed writes.
void RunTrain(const TrainArgs& a);

/// Watches an evaluation as it runs (`agrl eval --view`: live::EvalView).
/// The results are the same with a watcher and without.
class EvalWatcher {
 public:
  virtual ~EvalWatcher() = default;
  /// Before the first episode: the run's task set up for evaluation (it
  /// outlives End), the run's name and the number of episodes.
  virtual void Begin(const task::TaskSetup& s, const std::string& run_name, int episodes) = 0;
  /// After step `step` of episode `episode` (0-based), the world in that state.
  virtual void Step(int episode, int step) = 0;
  /// After the last episode.
  virtual void End() = 0;
};

/// The options of `agrl eval`.
struct EvalArgs {
  std::string run, hold_q, video;
  EvalWatcher* watcher = nullptr;  ///< watches the episodes (not owned)
  int episodes = 10, video_episode = 0;
  /// Which episodes --video holds, back to back: success (the first
  /// successful one), failure (the first failed one), all, or N (the first
  /// N); empty: episode video_episode.
  std::string episodes_to_record;
  /// The tuning scenes' stream (kEvalCommand: 700000 + seed + i), the
  /// scenes the presets were chosen on at seed 0.
  uint64_t seed = 0;
  /// >= 0: the held-out scenes of this stream (kHeldOut) instead.
  long long eval_seed = -1;
  bool json = false;
};

/// Evaluates a run's final policy and prints the result (JSON with json).
void RunEval(const EvalArgs& a);

/// progress.csv's header: one row per evaluation.
inline constexpr const char* kProgressHeader =
    "env_steps,updates,episodes,seconds,success_rate,steps_to_finish,robustness_mean,robustness_"
    "std,"
    "critic_loss,actor_loss,bc_loss";

/// A run's progress.csv: the rows up to `env_steps` (all: LLONG_MAX).
/// InputError naming the file and line when it is not one agrl wrote.
std::vector<learn::ProgressRow> ReadProgressCsv(const std::string& path, long long env_steps);
/// The same from the file's text (`path` names it in errors).
std::vector<learn::ProgressRow> ParseProgressCsv(const std::string& text, const std::string& path,
                                                 long long env_steps);

/// What a run directory says it was trained on: config.yaml's task file,
/// env and reward, and the world it recorded (scene.yaml; null in runs
/// from before scenes). InputError when it is not a run directory.
struct RunFiles {
  std::string task, env, reward;
  std::string formula, predicates_json;  ///< as recorded in config.yaml ("" when not)
  std::string config_path;
  std::shared_ptr<const sim::SceneSpec> scene;
};
RunFiles ReadRunFiles(const std::string& run_dir);

/// The final policy of a run (checkpoints/final.h5, with its observation
/// normaliser), checked against the task's formula and the observation
/// size (InputError otherwise).
std::unique_ptr<learn::Agent> LoadRunAgent(const std::string& run_dir, fsa::Formula formula,
                                           int obs_size, int action_size);

/// Evaluates the final policy of a run directory (config.yaml and
/// checkpoints/final.h5) over `episodes` seeded episodes, episode k's world
/// reset from seed first_scene + k (base::SeedFor's streams), from q0 (or with the
/// automaton held in `hold_q`); records episode `video_episode` (or the
/// episodes `episodes_to_record` names, see EvalArgs) as a video and/or a
/// filmstrip when the paths are not empty; `watcher` (when not null)
/// watches the episodes. InputError for bad input, and when interrupted
/// while watched.
learn::EvalResult EvaluateRunDir(const std::string& run_dir, int episodes, uint64_t first_scene,
                                 const std::string& hold_q = "", const std::string& video = "",
                                 const std::string& filmstrip = "", int video_episode = 0,
                                 std::vector<std::string>* state_names = nullptr,
                                 EvalWatcher* watcher = nullptr,
                                 const std::string& episodes_to_record = "");

}  // namespace agrl::experiment
