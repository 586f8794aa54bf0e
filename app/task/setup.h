#pragma once
// A task in its world as an MDP: the task file, the world (or the one a run
// recorded), the automaton and the reward's MDP. What training, evaluation
// and TaskEnv (the Python module's environments) build alike.

#include <memory>
#include <string>

#include "app/task/task.h"
#include "app/task/worlds.h"
#include "fsa/automaton.h"
#include "learn/mdp.h"
#include "sim/scene.h"
#include "sim/world.h"

namespace agrl::task {

struct TaskSetup {
  Task task;
  std::unique_ptr<sim::World> world;
  std::unique_ptr<WorldEnv> env;
  std::unique_ptr<fsa::Automaton> automaton;
  std::unique_ptr<learn::Mdp> mdp;
  learn::ProductOptions
      product;  ///< the product MDP's; the shaped one's failure penalty (and bonuses)
  std::string env_name, reward;
};

struct SetupOptions {
  std::string env;  ///< "arm", "point" or empty: the task file's
  /// "fsa" (the product), "shaped" (the paper's baseline) or "shaped-plus"
  /// (the baseline with ours' bonuses and its progress bits observed).
  std::string reward = "fsa";
  int horizon = -1;  ///< < 0: the task's
  learn::ProductOptions product;
  /// The world a run recorded (scene.yaml), over the task file's; null: the
  /// task file's.
  const sim::SceneSpec* scene = nullptr;
  /// The formula (canonical text) and predicates (JSON {name: definition})
  /// a run recorded in its config.yaml, over the task file's: when the file
  /// now says otherwise, the recorded ones are used and a note says so.
  /// Empty: the task file's.
  std::string formula, predicates_json;
  std::string recorded_in;  ///< the file they come from, for the note
};

/// Loads the task, builds its world, automaton and MDP (InputError, located,
/// for bad input; also for a reward other than fsa, shaped or shaped-plus).
std::unique_ptr<TaskSetup> MakeTaskSetup(const std::string& task_path, const SetupOptions& options);

/// The MDP of `s.reward` over s's env: the product with s.product, or the
/// shaped reward with discount `shaped_gamma` and s.product's failure
/// penalty for the world's termination (shaped-plus: and its bonuses).
std::unique_ptr<learn::Mdp> MakeMdp(const TaskSetup& s, double shaped_gamma);

/// "shaped" or "shaped-plus": a reward without the automaton product.
bool IsShaped(const std::string& reward);
/// The shaped MDP's options for s (its task's regions, s.reward's variant).
learn::ShapedOptions ShapedOptionsOf(const TaskSetup& s, double shaped_gamma);

}  // namespace agrl::task
