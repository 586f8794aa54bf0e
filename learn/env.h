#pragma once
// The interface learn trains against: a world with observations, actions
// and named features. learn never sees sim: the task wing adapts a sim
// world to Env (app/task/worlds.h). The MDPs over it are learn/mdp.h's.

#include <cstdint>
#include <string>
#include <vector>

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

}  // namespace agrl::learn
