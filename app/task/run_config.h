#pragma once
// The options of a training run, declared once: each key's name, type,
// range and meaning. The table parses `--config` files and the preset table
// (assets/presets.yaml), prints config.yaml and `agrl train --show-preset`,
// and checks every value where it is read.

#include <set>
#include <string>
#include <vector>

#include "app/task/task.h"
#include "fsa/automaton.h"
#include "learn/mdp.h"
#include "learn/trainer.h"
#include "sim/demonstrator.h"

namespace agrl::task {

/// Everything a run's options choose.
struct RunConfig {
  learn::TrainConfig train;
  learn::ProductOptions product;
  sim::DemonstratorConfig demo;  ///< the generated demonstrations (state feedback)
  std::string demo_order = "fixed";
  int num_demos = 50;
  /// Fewer demonstrations than this (a --demos file's, or num_demos
  /// generated) add the preset's few-demos sections (0: never).
  int few_demos_below = 0;
  /// total_steps is for tasks of up to three visits; each visit beyond two
  /// adds the budget once more (resolved before config.yaml is written).
  bool scale_steps_with_visits = false;
  /// The discount in double precision: the shaped baseline's. The agent and
  /// the product's reward use it rounded to float.
  double gamma = 0.99;

  RunConfig();
};

/// One option.
struct ConfigKey {
  std::string name, help;
  std::string expected;  ///< the accepted values, as refusals state them
};

/// Every option in config.yaml's order.
const std::vector<ConfigKey>& ConfigKeys();

/// ApplyConfig, which applies a YAML map of options, is in
/// app/task/internal/yaml.h.

/// "key: value" for one option.
std::string ConfigValue(const RunConfig& c, const std::string& key);

/// Every option as YAML lines, in ConfigKeys()'s order.
std::string ConfigLines(const RunConfig& c);

/// The robot kinds and demonstration settings a preset distinguishes.
struct PresetCase {
  bool arm = true;
  bool demos = true;
  bool few = false;  ///< fewer demonstrations than few_demos_below (with demos only)
};

/// The preset table: assets/presets.yaml unless `path` is given. A preset's
/// values: library defaults, then its sections `all`, the robot kind
/// (`point`, `arm`), `demos` or `no_demos`, and `<kind>_demos` or
/// `<kind>_no_demos`, each overriding the ones before.
RunConfig ResolvePreset(const std::string& name, PresetCase which, const std::string& path = "");

/// The presets the table defines, in its order.
std::vector<std::string> PresetNames(const std::string& path = "");

/// `agrl train --show-preset NAME`: every key, its value in each case, and
/// what it means.
std::string ShowPreset(const std::string& name, const std::string& path = "");

/// What `agrl train` is asked for, beside the task.
struct RunRequest {
  std::string preset = "fast";
  bool demos = true;
  bool shaped = false;   ///< the shaped baseline: no product, so no counterfactual experience
  long long steps = -1;  ///< --steps (-1: the preset's)
  /// --end-after: end the run after this many env steps, its schedules those
  /// of its whole budget (0: at the budget).
  long long end_after = 0;
  int num_demos = 0;    ///< --num-demos (0: the preset's)
  int demo_count = -1;  ///< the --demos file's demonstrations (-1: generated, num_demos)
  std::string config;   ///< --config file (empty: none)
};

/// The run's options: the preset for the task's robot kind and the
/// request's demonstrations, the visits scaling, --steps, --num-demos, then
/// the --config file (config.yaml's lines that choose nothing are refused
/// by name).
RunConfig ResolveRunConfig(const Task& task, const fsa::Automaton& automaton,
                           const RunRequest& request);

/// What a run is, beside its options: config.yaml's other lines.
struct RunIdentity {
  std::string task_path, env, reward, preset, demos;
  unsigned long long seed = 0;
  long long demo_transitions = 0;
  std::string formula, predicates, scene_hash;
};

/// config.yaml: the identity lines, then every option.
std::string ConfigYaml(const RunIdentity& id, const RunConfig& c);

/// The keys whose lines differ between two config.yaml texts, as
/// "key: A, now B" (keys in `ignore` skipped).
std::vector<std::string> ConfigDifferences(const std::string& saved, const std::string& now,
                                           const std::set<std::string>& ignore = {});

/// A short fingerprint of a resolved scene's YAML (its first line, naming
/// the source file, left out).
std::string SceneHash(const std::string& yaml);

}  // namespace agrl::task
