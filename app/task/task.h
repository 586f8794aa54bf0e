#pragma once
// Task files: a formula, its predicates, the scene it runs in.
//
//   scene: ../scenes/paper.yaml   # or an inline mapping; default: the paper's
//   env: arm              # or point: the scene's robot, or the point robot among its regions
//   horizon: 100
//   epsilon: 0.05
//   formula: F (red & F (green & F blue))
//   predicates: {red: "dist_red < 0.05", ...}   # optional: every region is a predicate

#include <memory>
#include <string>

#include "fsa/automaton.h"
#include "fsa/parse.h"
#include "sim/scene.h"
#include "sim/world.h"

namespace agrl::task {

struct Task {
  std::string path;
  std::string env = "arm";
  int horizon = 100;
  double epsilon = 0.05;
  std::string formula_text;
  /// The shaped-reward baseline: its regions and whether their order matters
  /// (r_phi1) or not (r_phi2). From `shaped: {regions: [...], ordered: B}`.
  std::vector<std::string> shaped_regions = {"red", "green", "blue"};
  bool shaped_ordered = true;
  std::unique_ptr<fsa::PredicateTable> predicates = std::make_unique<fsa::PredicateTable>();
  fsa::ParseResult parsed;
  /// The resolved scene (with `env` applied) and its YAML text as written
  /// (empty: the paper's scene, from no `scene:` key).
  sim::SceneSpec scene;
  std::string scene_yaml;
  int formula_line = 1, formula_column = 1;  ///< where the formula starts in the file
  fsa::Formula formula() const { return parsed.formula; }
};

/// Loads a task file and its scene: YAML errors, unknown keys, formula and
/// predicate errors, each located in the file. `env` ("arm", "point" or
/// empty) overrides the file's. The task's predicates come first; every
/// region it does not define is a predicate of its own name.
Task LoadTask(const std::string& path, const std::string& env = "");
/// The formula's features must be the world's (carets into the task file).
void CheckTaskFeatures(const Task& task, const std::vector<std::string>& features);
/// LoadTask(path) and CheckTaskFeatures(features).
Task LoadTask(const std::string& path, const std::vector<std::string>& features);

/// A task and its world (horizon < 0: the task's).
struct TaskWorld {
  Task task;
  std::unique_ptr<sim::World> world;
};
TaskWorld LoadTaskWorld(const std::string& path, const std::string& env = "", int horizon = -1);

/// Predicates as a JSON object {"name": "definition", ...}.
std::string PredicatesJson(const fsa::PredicateTable& table);

/// Parses a formula with the given predicates (InputError with carets).
fsa::ParseResult ParseWithPredicates(const std::string& text, const fsa::PredicateTable& preds,
                                     const std::string& source_name);

}  // namespace agrl::task
