#pragma once
// Experiments: `agrl experiment` (tasks x methods x seeds as `agrl train`
// runs in parallel, then evaluations, figures, the table, videos and the
// report) and `agrl plot`, as functions.

#include <string>
#include <vector>

namespace agrl::experiment {

/// The presets were chosen on training seeds 0-2 (assets/presets.yaml):
/// the experiment's runs start after them, so that what it reports is out
/// of sample.
inline constexpr int kFirstReportedSeed = 3;
/// The final evaluation's trials per run on the held-out scenes, and on the
/// tuning scenes the presets were chosen on (700000-700049), side by side.
inline constexpr int kHeldOutTrials = 100;
inline constexpr int kTuningTrials = 50;

/// The options of `agrl experiment`.
/// Empty, 0 and -1: unset (--resume takes them from the experiment's
/// experiment.yaml, else the defaults: preset quick, tasks 1,2, training
/// seeds from kFirstReportedSeed, 100 final trials per run on the held-out
/// scenes of stream 0).
struct ExperimentArgs {
  std::string preset, tasks, methods, env, out;
  int seeds = 0, jobs = 2, episodes = 0;
  /// The runs' training seeds: first_seed, first_seed + 1, ...
  long long first_seed = -1;
  /// The held-out scenes' stream (base::Stream::kHeldOut) of the final evaluation.
  long long eval_seed = -1;
  long long steps = 0;
  bool resume = false;
  /// "" (local, or with --resume on a Slurm experiment: its state), local or slurm.
  std::string launcher;
  std::string sbatch_args;  ///< slurm: more #SBATCH options
  bool dry_run = false;     ///< slurm: write and print the scripts, submit nothing
  bool aggregate = false;   ///< train nothing: evaluate and report what finished
};

/// Runs (or, resuming, continues) an experiment into `a.out`; with
/// --launcher slurm submits it; with --aggregate reports it.
void RunExperiment(const ExperimentArgs& a);

/// The learning-curve figure of any runs, at `out` (.png or .svg) with its
/// .csv and .gp beside it.
void RunPlot(const std::vector<std::string>& run_dirs, const std::string& out);

}  // namespace agrl::experiment
