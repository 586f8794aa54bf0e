#pragma once
// What `agrl experiment` and `agrl plot` need from `agrl train` runs.

#include <string>

#include "learn/trainer.h"

namespace agrl::app {

/// Evaluates the final policy of a run directory (config.yaml and
/// checkpoints/final.h5) over `episodes` seeded episodes from q0 (or with the
/// automaton held in `hold_q`); records episode 0 as a video and/or a
/// filmstrip when the paths are not empty. Throws InputError.
learn::EvalResult EvaluateRunDir(const std::string& run_dir, int episodes, uint64_t seed,
                                 const std::string& hold_q = "", const std::string& video = "",
                                 const std::string& filmstrip = "");

}  // namespace agrl::app
