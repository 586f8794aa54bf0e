#pragma once
// The Slurm launcher of `agrl experiment`: the job-array script (one
// `agrl train` run per array index), the aggregate script (evaluations,
// figures, table, videos, report) that waits for it, their submission with
// sbatch, and the queue's view of them through squeue.

#include <map>
#include <string>
#include <vector>

namespace agrl::experiment {

/// One array task: `agrl train ARGS... --out DIR [--resume]`.
struct SlurmRun {
  std::string name, dir;                ///< dir: absolute
  std::vector<std::string> train_args;  ///< after `agrl train`, without --out and --resume
  double minutes = 0;                   ///< the estimated wall time of the whole run
};

/// What both scripts are made of.
struct SlurmJob {
  std::string agrl;  ///< the agrl executable, absolute
  std::string out;   ///< the experiment directory, absolute
  std::vector<SlurmRun> runs;
  std::vector<std::string> aggregate_args;  ///< after `agrl`
  double aggregate_minutes = 0;
  /// `#SBATCH` lines the user asked for (ParseSbatchArgs), written after
  /// agrl's defaults so that they override them.
  std::vector<std::string> sbatch_lines;
  int signal_seconds = 300;  ///< SIGUSR1 this long before the time limit
};

/// --sbatch-args "--partition=gpu --time=2:00:00 -A proj": one `#SBATCH`
/// line per option (an option and the words after it up to the next one).
/// InputError for quotes, backslashes, newlines or a word before any option.
std::vector<std::string> ParseSbatchArgs(const std::string& args);

/// Slurm's time format, D-HH:MM:SS, of `minutes` rounded up to a minute.
std::string SlurmTime(double minutes);

/// runs.sbatch: a job array over `indices` (into job.runs).
std::string RunsScript(const SlurmJob& job, const std::vector<int>& indices);

/// aggregate.sbatch.
std::string AggregateScript(const SlurmJob& job);

/// InputError naming Debian's slurm-client when sbatch is not on PATH.
void RequireSbatch();

/// `sbatch --parsable [extra...] SCRIPT`: the job id. RequireSbatch's
/// error when it is missing, and sbatch's own message when it refuses.
std::string Sbatch(const std::string& script, const std::vector<std::string>& extra = {});

/// The path of `program` on PATH, or "" (a name with a slash: itself if it
/// is executable).
std::string FindProgram(const std::string& program);

/// The state squeue reports for each array index of `array_id` that is
/// still in the queue (PENDING, RUNNING, REQUEUED, ...). Empty when the
/// array has left the queue; `error` says why squeue could not be asked.
std::map<int, std::string> QueueStates(const std::string& array_id, std::string* error);

/// The state of a plain job id in the queue, or "" when it has left it.
std::string QueueState(const std::string& job_id, std::string* error);

}  // namespace agrl::experiment
