#pragma once
// The interface learn trains against, and the FSA-augmented MDP on top of
// it (TASK_LANGUAGE.md, "The FSA-augmented MDP and its reward"). learn never
// sees sim: app adapts a sim world to Env.

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fsa/automaton.h"
#include "fsa/robustness.h"

namespace agrl::learn {

struct EnvStep {
  bool terminated = false;  ///< the world ended the episode (the gripper hit the table)
  bool truncated = false;   ///< the horizon
};

class Env {
 public:
  virtual ~Env() = default;
  virtual int observation_size() const = 0;
  virtual int action_size() const = 0;
  virtual double action_limit() const = 0;  ///< actions in [-limit, limit]
  virtual const std::vector<std::string>& feature_names() const = 0;
  virtual int horizon() const = 0;
  virtual void Reset(uint64_t seed) = 0;
  virtual EnvStep Step(const double* action) = 0;
  virtual void Observe(double* observation) const = 0;
  virtual void Features(double* features) const = 0;
};

/// How an MDP step ended.
struct Transition {
  double reward = 0;
  bool done = false;     ///< the episode is over (any reason)
  bool terminal = false; ///< no bootstrapping: success, failure, or the world's termination
  bool success = false;  ///< reached qf
};

/// A reward and episode structure over an Env: the product with the
/// automaton (ours) or the paper's shaped reward (the baseline).
class Mdp {
 public:
  virtual ~Mdp() = default;
  virtual int observation_size() const = 0;
  virtual int action_size() const = 0;
  virtual double action_limit() const = 0;
  /// A new episode; `curriculum` starts the automaton in a random
  /// non-final, non-trap state (the paper), else in q0.
  virtual void Reset(uint64_t seed, bool curriculum) = 0;
  virtual Transition Step(const double* action) = 0;
  virtual void Observe(double* observation) const = 0;
  /// The automaton state (the product's q; for the baseline, the task
  /// automaton tracked alongside, which the policy does not see).
  virtual int q() const = 0;
  virtual const Env& env() const = 0;
  /// Hold q fixed (evaluation of the per-state skills); -1 releases it.
  virtual void HoldQ(int q) = 0;
};

struct ProductOptions {
  double rho_max = 1.0;           ///< robustness of `true` in the reward
  double success_bonus = 0.0;     ///< added on reaching qf
  double failure_penalty = 0.0;   ///< added on reaching the trap
  /// Ending an episode early must not beat finishing it: on the trap or the
  /// world's termination, the worst reward for the rest of the horizon is
  /// added, discounted by gamma.
  bool penalize_early_end = true;
  /// Symmetrically, reaching qf early is worth the best reward for the rest
  /// of the horizon: the task holds for every remaining step. Without it,
  /// hovering just outside the first region (reward about 0 per step) beats
  /// completing the task (negative rewards while heading for the next one).
  /// Off by default: measured, the large terminal value destabilised the
  /// critic on the point world (0 % success at 30k steps either way).
  bool reward_early_success = false;
  /// Added when q moves to another non-trap state (0: the paper's reward).
  double progress_bonus = 0.0;
  double gamma = 0.99;
};

/// sum_{k < remaining} gamma^k * worst: the value of the steps an early end skips.
double EarlyEndPenalty(int remaining, double worst, double gamma);

/// (s, q): observation = env observation ++ one-hot(q); r_t = rho(s_{t+1}, D_{q_t}).
std::unique_ptr<Mdp> MakeProductMdp(Env& env, const fsa::Automaton& automaton,
                                    const ProductOptions& options = {});

/// The paper's shaped reward on the original MDP (the policy sees s only):
/// progress bits b over the regions, epsilon - |p| of the next region(s),
/// -2 otherwise. `ordered`: r_phi1 (regions in order), else r_phi2 (any
/// order). Region i is reached when feature dist_<region i> < epsilon.
std::unique_ptr<Mdp> MakeShapedMdp(Env& env, const fsa::Automaton& automaton,
                                   const std::vector<std::string>& regions, bool ordered,
                                   double epsilon, double gamma = 0.99);

/// The shaped reward of one step: b before the step, distances after it.
double ShapedReward(unsigned b, const std::vector<double>& dist, bool ordered, double epsilon);

}  // namespace agrl::learn
