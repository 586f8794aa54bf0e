#pragma once
// Inside `agrl experiment` (app/experiment/experiment.cc, experiment_slurm.cc):
// an experiment's plan (its tasks, methods and runs), and the Slurm
// launcher's records of it. Not installed.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "app/experiment/experiment.h"
#include "app/task/run_config.h"

namespace agrl::experiment::internal {

namespace fs = std::filesystem;

// The paper's Table 1 (average steps to finish; failures count as the horizon).
struct PaperRow {
  const char* method;
  const char* label;
  double task1, task2;
  const char* reward;  ///< agrl train --reward: fsa, shaped or shaped-plus
  bool demos;
  /// The method's options over the preset's, as a --config file (null: none):
  /// the ablations' counterfactual experience (crm) or bonuses.
  const char* config = nullptr;
};
/// `s` as a gnuplot string expression: single-quoted (no backquote or
/// macro substitution inside), or with quotes a parenthesized concatenation
/// of single-quoted pieces and "'"; control characters as visible escapes
/// (base::Printable). Every text agrl writes
/// into a gnuplot script (titles, labels, file names) passes through it.
std::string GnuplotString(std::string_view s);
/// `s` as a field of the figures' data files: commas and control
/// characters escaped, as gnuplot splits at every comma.
std::string CsvField(std::string_view s);

/// The method named `name`; InputError listing the methods when unknown.
const PaperRow& Method(const std::string& name);

// A task of the experiment: the paper's 1 or 2, or a task file.
struct TaskEntry {
  std::string key;    ///< run names and table columns: task1, task2, or the file's stem
  std::string label;  ///< figures and tables: "Task 1", or the file's stem
  std::string path;   ///< absolute
  int paper = 0;      ///< 1 or 2: the paper's task (its Table 1 column); 0: none
};

struct RunSpec {
  int task = 0;  ///< index into the experiment's tasks
  std::string task_path, method, name;
  int seed = 0;
  fs::path dir;
};

struct Preset {
  std::string env, train_preset, methods;
  int seeds;
  long long steps;  ///< every run's budget (0: agrl train's for the env and demos)
  /// When > 0 (and steps is 0): runs without demonstrations end after this
  /// many env steps, the first part of their whole budget (--end-after).
  long long no_demo_steps;
};

/// A run's budget (--steps): -1 for agrl train's default.
long long RunSteps(const Preset& p);
/// Where a run ends short of its budget (--end-after): 0 for at its end.
long long RunEndAfter(const Preset& p, const PaperRow& m);
/// agrl train's request for run r of preset p (its --config aside).
task::RunRequest RequestOf(const RunSpec& r, const Preset& p);
/// The ablations' --config file (DIR/method.yaml), empty for the others.
fs::path MethodConfig(const fs::path& run_dir, const PaperRow& m);
/// Writes it (the method's config) in run_dir; nothing for the methods without one.
void WriteMethodConfig(const fs::path& run_dir, const PaperRow& m);
/// DIR/done exists: the run finished.
bool Finished(const RunSpec& r);
/// A run that was started and stopped at a checkpoint: --resume continues it.
bool Resumable(const RunSpec& r);
/// `agrl train` for `r`, after the command name and without --out and
/// --resume: what both launchers run.
std::vector<std::string> TrainCommand(const RunSpec& r, const Preset& p);

// An experiment's runs, with every input checked.
struct Plan {
  Preset p;
  std::vector<TaskEntry> entries;
  std::vector<int> tasks;
  std::vector<std::string> methods;
  std::vector<RunSpec> runs;
  fs::path out;            ///< absolute
  int first_seed = 0;      ///< the runs' training seeds start here
  uint64_t eval_seed = 0;  ///< the held-out scenes' stream of the final evaluation
  int episodes = 0;        ///< held-out trials per final policy
};

/// --tasks as it would be given from anywhere: 1 and 2, or absolute paths.
std::string TasksOption(const Plan& plan);

// --- the Slurm launcher (experiment_slurm.cc) ---------------------------------

/// One `agrl experiment --launcher slurm` submission (DIR/slurm/submitted.yaml).
struct Submission {
  std::string runs, aggregate;
  std::vector<int> indices;
};

/// The submissions of the experiment, oldest first (none when not submitted).
std::vector<Submission> ReadSubmissions(const Plan& plan);

// Where each run stands: done, failed, or what the queue says of its latest
// array task; "" when the queue holds nothing of it.
struct RunState {
  std::string state, detail;
  bool active = false;  ///< in the queue (pending, running, requeued, ...)
  std::string job;      ///< active: its array task, ARRAY_INDEX
};

/// Every run's state; `queue_error` says why squeue could not be asked.
std::vector<RunState> RunStates(const Plan& plan, const std::vector<Submission>& subs,
                                std::string* queue_error);
/// What DIR/failed (written by runs.sbatch) says: "exit N in Slurm job J".
std::string FailureOf(const RunSpec& r);
/// `agrl experiment --resume` on a submitted experiment: where every run
/// and the aggregate stand.
void PrintStatus(const Plan& plan, const std::vector<Submission>& subs);
/// Writes DIR/slurm/{runs,aggregate}.sbatch and submits them (the
/// aggregate after the array), unless --dry-run.
void SubmitToSlurm(const Plan& plan, const ExperimentArgs& a);

}  // namespace agrl::experiment::internal
