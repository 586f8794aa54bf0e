#pragma once
// Demonstrations and rollouts: `agrl demos generate|info|import` and
// `agrl rollout` as functions. Each throws InputError for bad input.

#include <cstdint>
#include <string>

namespace agrl::app {

/// `agrl demos generate`: scripted demonstrations of a task, each checked
/// against its automaton, written atomically as a robomimic-style file.
/// Without a preset, the paper's style (timed minimum-jerk plans of about
/// 12 s, demonstration i seeded seed + i, every one required); with one,
/// the state-feedback demonstrations `agrl train --preset P --seed S
/// [--config F] [--num-demos N]` generates, exactly.
struct GenerateArgs {
  std::string task, out, env;
  int n = 0;  ///< 0: 50, or the preset's num_demos
  uint64_t seed = 0;
  std::string preset;  ///< empty: the paper's style
  std::string config;  ///< with a preset: the run's --config file
};
void RunGenerate(const GenerateArgs& args);

/// `agrl demos info`: a demo file's task, scene, robot and demonstrations.
void RunInfo(const std::string& path, bool json);

/// `agrl demos import`: a CSV of human demonstrations into a demo file.
void RunImport(const std::string& csv, const std::string& task_path, const std::string& out,
               const std::string& env_flag);

/// `agrl rollout`: one episode of a random or zero policy, as a CSV trace.
struct RolloutArgs {
  std::string task, env, policy = "random", csv;
  uint64_t seed = 0;
};
void RunRollout(const RolloutArgs& args);

}  // namespace agrl::app
