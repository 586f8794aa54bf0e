#pragma once
// What `agrl experiment` and `agrl plot` need from `agrl train` runs.

#include <string>
#include <vector>

#include "learn/trainer.h"

namespace agrl::app {

/// progress.csv's header: one row per evaluation.
inline constexpr const char* kProgressHeader =
    "env_steps,updates,episodes,seconds,success_rate,steps_to_finish,robustness_mean,robustness_std,"
    "critic_loss,actor_loss,bc_loss";

/// A run's progress.csv: the rows up to `env_steps` (all: LLONG_MAX).
/// InputError naming the file and line when it is not one agrl wrote.
std::vector<learn::ProgressRow> ReadProgressCsv(const std::string& path, long long env_steps);

/// Evaluates the final policy of a run directory (config.yaml and
/// checkpoints/final.h5) over `episodes` seeded episodes from q0 (or with the
/// automaton held in `hold_q`); records episode 0 as a video and/or a
/// filmstrip when the paths are not empty. Throws InputError.
learn::EvalResult EvaluateRunDir(const std::string& run_dir, int episodes, uint64_t seed,
                                 const std::string& hold_q = "", const std::string& video = "",
                                 const std::string& filmstrip = "", int video_episode = 0,
                                 std::vector<std::string>* state_names = nullptr);

}  // namespace agrl::app
