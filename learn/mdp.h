#pragma once
// The MDPs over an Env: the FSA-augmented product with the task's
// automaton, its reward and counterfactual transitions (docs/task_language.md,
// "The reward"), and the paper's shaped reward ("The shaped baseline").

#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "fsa/automaton.h"
#include "fsa/robustness.h"
#include "learn/env.h"

namespace agrl::learn {

/// How an MDP step ended.
struct Transition {
  double reward = 0;
  bool done = false;      ///< the episode is over (any reason)
  bool terminal = false;  ///< no bootstrapping: success, failure, or the world's termination
  bool success = false;   ///< reached qf
};

struct ProductModel;
struct StepLabel;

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
  /// An upper bound on the discounted return from any state: the critic's
  /// targets are clipped to it (they can only exceed it by extrapolation).
  virtual double value_max() const = 0;
  /// The product's automaton and reward, for counterfactual experience;
  /// null for an MDP without one (the shaped baseline).
  virtual const ProductModel* product() const { return nullptr; }
  /// What the last Step() read from the world: its letter, the atoms'
  /// robustness (AtomEvaluator layout) and the world's termination. Only
  /// an MDP with a product() has one.
  virtual StepLabel label() const;
};

struct ProductOptions {
  double rho_max = 1.0;  ///< robustness of `true` in the reward
  /// Added on reaching qf. With the paper's reward alone the values of the
  /// later automaton states are negative (robustness is negative on the way
  /// to each next region, and nothing follows qf), so discounting rewards
  /// putting them off: hovering just outside a region (reward about 0 per
  /// step) beats entering it (docs/learning.md, "Choices the code makes").
  double success_bonus = 20.0;
  /// Subtracted on reaching the trap or the world's termination (the arm's
  /// gripper at the table): smaller, ending the episode on the table beats
  /// the negative rewards of finishing.
  double failure_penalty = 20.0;
  /// Credit the terminal step with the discounted tail of an absorbing qf
  /// (D = true: rho_max per step, gamma * rho_max / (1 - gamma) in all) or
  /// trap (-rho_max per step). Off: the tail (99 at gamma 0.99) drowns the
  /// per-step rewards in the critic's error and slows learning.
  bool absorbing = false;
  /// Added when q moves to another non-trap state (0: the paper's reward).
  double progress_bonus = 0.0;
  double gamma = 0.99;
};

/// The product's parts that turn one env step into the transition of every
/// automaton state (counterfactual experience, after reward machines' CRM).
struct ProductModel {
  const fsa::Automaton* automaton = nullptr;
  ProductOptions options;
  int env_obs_size = 0;     ///< the observation is env obs ++ one-hot(q)
  std::vector<int> active;  ///< the non-final, non-trap states
};

struct StepLabel {
  uint64_t letter = 0;
  const double* atom_rho = nullptr;
  bool world_terminated = false;
};

/// sum_{k >= 1} gamma^k * value: the tail of an absorbing state whose every
/// step is worth `value`.
double AbsorbingTail(double value, double gamma);

/// The product's reward for q -> next on a state whose atom robustness is
/// `atom_rho` (AtomEvaluator layout): rho(s', D_q), plus the bonuses and
/// absorbing tails of `options`. `world_terminated`: the world ended the
/// episode. The MDP and the demonstration buffer both use it.
double ProductReward(const fsa::Automaton& automaton, const ProductOptions& options, int q,
                     int next, const double* atom_rho, bool world_terminated);

/// Whether the product's step q -> next ends the episode (qf, the trap, or
/// the world's termination).
bool ProductTerminal(const fsa::Automaton& automaton, int next, bool world_terminated);

/// One step of the product from q on a state whose letter and atom
/// robustness are given: where it goes, its reward and whether it ends the
/// episode. The counterfactual buffer and ProductRun share it.
struct ProductOutcome {
  int next = 0;
  double reward = 0;
  bool terminal = false;
};
inline ProductOutcome ProductTransition(const fsa::Automaton& automaton,
                                        const ProductOptions& options, int q, uint64_t letter,
                                        const double* atom_rho, bool world_terminated) {
  const int next = automaton.Step(q, letter);
  return {next, ProductReward(automaton, options, q, next, atom_rho, world_terminated),
          ProductTerminal(automaton, next, world_terminated)};
}

/// An upper bound on the product's discounted return. Positive robustness
/// of D_q means leaving q, so when the non-final, non-trap states form no
/// cycle a return holds at most one positive step per state of the longest
/// path, then the success bonus; otherwise rho_max / (1 - gamma) + bonuses.
double ProductValueBound(const fsa::Automaton& automaton, const ProductOptions& options);

/// The product's bookkeeping over a caller's own states, given as feature
/// vectors (the Python ProductWrapper around a user's environment): the
/// automaton state, the reward and the end of each step, and the
/// counterfactual transitions of every other automaton state. No
/// allocation after construction.
class ProductRun {
 public:
  /// Features named `feature_names`; the atoms' features must be among them.
  ProductRun(const fsa::Automaton& automaton, const std::vector<std::string>& feature_names,
             const ProductOptions& options = {});
  /// A new episode at the state `features`: q0 after reading it.
  int Reset(const double* features);
  /// One step to the state `features` (the world's own termination in
  /// `world_terminated`): reward rho(s', D_q) with the options' bonuses.
  Transition Step(const double* features, bool world_terminated = false);
  int q() const { return q_; }
  /// Each atom's robustness at the last state read.
  std::span<const double> atom_rho() const { return {rho_.data(), rho_.size() - 1}; }
  uint64_t letter() const { return letter_; }
  /// The non-final, non-trap states: those counterfactual transitions start from.
  const std::vector<int>& active() const { return model_.active; }
  /// For each active() state q (index k): where the last state read takes
  /// it, its reward and whether that ends the episode. Call after Step().
  void Counterfactual(int* next, double* reward, uint8_t* terminal) const;
  const ProductModel& model() const { return model_; }

 private:
  ProductModel model_;
  fsa::AtomEvaluator atoms_;
  std::vector<double> rho_;  // one slot more than the atoms (AtomEvaluator's layout)
  uint64_t letter_ = 0;
  bool world_terminated_ = false;
  int q_ = 0;
};

/// (s, q): observation = env observation ++ one-hot(q); r_t = rho(s_{t+1}, D_{q_t}).
std::unique_ptr<Mdp> MakeProductMdp(Env& env, const fsa::Automaton& automaton,
                                    const ProductOptions& options = {});

/// The shaped baseline. The paper's (`shaped`): progress bits b over the
/// regions, epsilon - |p| of the next region(s), -2 otherwise, on the
/// original MDP (the policy sees s only). `ordered`: r_phi1 (regions in
/// order), else r_phi2 (any order). Region i is reached when feature
/// dist_<region i> < epsilon. The world's termination (the gripper at the
/// table) costs `termination_penalty`, as a failure does in the product.
/// `shaped-plus` (observe_progress): the same reward plus ours' bonuses
/// (success_bonus at the task's end, progress_bonus for each region
/// reached), with b in the observation (one 0/1 per region, after the
/// world's), so that it knows which sub-goals it has met, as ours knows q.
struct ShapedOptions {
  std::vector<std::string> regions;
  bool ordered = true;
  double epsilon = 0.02, gamma = 0.99, termination_penalty = 20.0;
  bool observe_progress = false;
  double success_bonus = 0, progress_bonus = 0;
};

/// The shaped reward's bookkeeping, as the MDP and the demonstrations'
/// transitions both keep it: which regions are reached (b), and one step's
/// reward from the distances to the regions after it.
class ShapedProgress {
 public:
  explicit ShapedProgress(const ShapedOptions& o) : o_(o) {}
  /// A new episode: b from the distances at its start.
  void Reset(const double* dist) {
    b_ = 0;
    Update(dist);
  }
  /// One step to a state at distances `dist`: its reward (b before the
  /// step), then b updated. `success`: the task's automaton reached qf;
  /// `terminated`: the world ended the episode.
  double Step(const double* dist, bool success, bool terminated);
  unsigned bits() const { return b_; }
  int regions() const { return static_cast<int>(o_.regions.size()); }
  /// Region i reached (the observation's 0/1 with observe_progress).
  bool reached(int i) const { return (b_ >> i & 1u) != 0; }
  /// The largest return the reward allows (what the critic's targets are clipped to).
  double value_max() const;

 private:
  /// Sets the bits of the regions reached; returns how many were new.
  int Update(const double* dist);
  ShapedOptions o_;
  unsigned b_ = 0;
};

std::unique_ptr<Mdp> MakeShapedMdp(Env& env, const fsa::Automaton& automaton,
                                   const ShapedOptions& options);

/// The shaped reward of one step: b before the step, distances after it.
double ShapedReward(unsigned b, const std::vector<double>& dist, bool ordered, double epsilon);
/// The same over `n` distances.
double ShapedReward(unsigned b, const double* dist, int n, bool ordered, double epsilon);

}  // namespace agrl::learn
