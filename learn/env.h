#pragma once
// The interface learn trains against: a world with observations, actions
// and named features. learn never sees sim: the task wing adapts a sim
// world to Env (app/task/worlds.h). The MDPs over it are learn/mdp.h's.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace agrl::learn {

/// Hindsight relabelling of region positions, for an Env whose regions it
/// can move (Env::relabeller()): what a state must be recorded with, new
/// centres for an episode, and a recorded state's observation and features
/// under them.
class RegionRelabeller {
 public:
  virtual ~RegionRelabeller() = default;
  /// Doubles per recorded state, and per set of region centres.
  virtual int state_size() const = 0;
  virtual int centres_size() const = 0;
  /// The Env's current state as Relabel needs it (after Reset or Step).
  virtual void RecordState(double* state) const = 0;
  /// The current episode's region centres.
  virtual void Centres(double* centres) const = 0;
  /// New centres for an episode of `count` recorded states (`states`, one
  /// after another) from `centres`; returns how many regions moved (0: keep
  /// the episode as it was).
  virtual int Propose(const double* states, int count, const double* centres, std::mt19937_64& rng,
                      double* out) const = 0;
  /// A recorded state's observation and features under `centres`.
  virtual void Relabel(const double* state, const double* centres, double* observation,
                       double* features) const = 0;
};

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
  /// Hindsight relabelling of its regions (null: not supported).
  virtual const RegionRelabeller* relabeller() const { return nullptr; }
};

}  // namespace agrl::learn
