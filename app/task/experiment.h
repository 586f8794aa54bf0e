#pragma once
// Experiments: `agrl experiment` (tasks x methods x seeds as `agrl train`
// runs in parallel, then evaluations, figures, the table, videos and the
// report) and `agrl plot`, as functions.

#include <string>
#include <vector>

namespace agrl::app {

/// The options of `agrl experiment`.
struct ExperimentArgs {
  std::string preset = "quick", tasks = "1,2", methods, env, out;
  int seeds = 0, jobs = 2, episodes = 50;  // final trials per run: 10-trial rates are +-15 %
  long long steps = 0;
  bool resume = false;
};

/// Runs (or, resuming, continues) an experiment into `a.out`.
void RunExperiment(const ExperimentArgs& a);

/// The learning-curve figure of any runs, at `out` (.png or .svg) with its
/// .csv and .gp beside it.
void RunPlot(const std::vector<std::string>& run_dirs, const std::string& out);

}  // namespace agrl::app
