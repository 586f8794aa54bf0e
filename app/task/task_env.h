#pragma once
// A task in its world as one environment with Gymnasium's episode
// structure (reset, step, terminated and truncated, render), and n of them
// stepped in threads: what the Python module's agrl.make and
// agrl.VectorEnv wrap, without Python.

#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "app/task/setup.h"
#include "fsa/automaton.h"
#include "learn/env.h"
#include "media/media.h"
#include "render/renderer.h"
#include "sim/scene.h"
#include "sim/world.h"

namespace agrl::task {

/// The task, world, reward and product options (SetupOptions), and the
/// frame size and camera of Render().
struct TaskEnvOptions : SetupOptions {
  media::RecorderOptions render;
};

/// How one step ended.
struct TaskEnvStep {
  double reward = 0;
  bool terminated = false;  ///< qf, the trap, or the world's termination
  bool truncated = false;   ///< the horizon
  bool success = false;     ///< qf reached
};

/// Misuse of an environment (a step before reset or after the episode's
/// end, a NaN action): the caller's bug, not bad input.
class EnvUsageError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

class TaskEnv {
 public:
  /// Loads the task file and builds its world and automaton (InputError,
  /// located, for a bad task).
  TaskEnv(const std::string& task_path, const TaskEnvOptions& options = {});
  ~TaskEnv();
  TaskEnv(TaskEnv&&) noexcept;

  /// The product's observation (the world's ++ one-hot(q)) with reward
  /// "fsa"; the world's alone with "shaped".
  int observation_size() const;
  int action_size() const;
  double action_limit() const;  ///< actions are clipped to [-limit, limit]
  int horizon() const;

  /// A new episode from `seed`: the same seed gives the same episode, bit
  /// for bit, as `agrl rollout --seed` and the CLI's evaluations.
  void Reset(uint64_t seed);
  /// One control step (action of action_size()). EnvUsageError before
  /// Reset(), after the episode ended, or for a non-finite action.
  TaskEnvStep Step(const double* action);
  /// The current observation (observation_size() values).
  void Observe(double* observation) const;

  bool done() const;
  /// Reset and not done: Step() may be called.
  bool stepping() const;
  int steps() const;       ///< steps since the reset
  int q() const;           ///< the automaton state after the current world state
  int previous_q() const;  ///< before the last step (q() after a reset)
  /// Each atom's robustness at the current state (the automaton's atom order).
  std::span<const double> atom_rho() const;
  /// The world's features now (feature_names() order).
  std::span<const double> features() const;
  const std::vector<std::string>& feature_names() const;
  /// rho(phi, 0, t): the robustness of the episode so far.
  double robustness_so_far();

  const Task& task() const;
  const fsa::Automaton& automaton() const;
  const sim::World& world() const;

  /// The world as it is now, rendered offscreen: with the automaton and
  /// the overlay's values (`overlay`), or the world view alone.
  const render::Image& Render(bool overlay);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// n environments of one task, stepped together by `threads` threads. An
/// environment whose episode ends is reset at once with the next seed of
/// its own sequence (Gymnasium's vector envs and SB3's VecEnv do the
/// same), and the observation it ended with is kept in final_observation.
class VectorTaskEnv {
 public:
  VectorTaskEnv(const std::string& task_path, int n, int threads,
                const TaskEnvOptions& options = {});
  ~VectorTaskEnv();

  int size() const;
  int threads() const;
  int observation_size() const;
  int action_size() const;
  const TaskEnv& env(int i) const;

  /// Resets environment i with seeds[i] (which also seeds the sequence its
  /// later episodes take); writes the observations (n x obs).
  void Reset(const uint64_t* seeds, double* observations);
  /// Batched outputs of Step(), row-major, one row per environment.
  struct Batch {
    double* observations;        ///< n x observation_size
    double* rewards;             ///< n
    uint8_t* terminated;         ///< n
    uint8_t* truncated;          ///< n
    uint8_t* success;            ///< n
    int32_t* q;                  ///< n: the automaton state after the step (before a reset)
    double* final_observations;  ///< n x observation_size: valid where the episode ended
  };
  /// Steps every environment with its row of `actions` (n x action_size),
  /// in the threads. Deterministic: the same as stepping each one alone.
  void Step(const double* actions, const Batch& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace agrl::task
