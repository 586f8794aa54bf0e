#pragma once
// DDPG (Lillicrap et al.) with a behaviour-cloning term (the paper, after
// Nair et al.): L_actor = -mean Q(s, pi(s)) + lambda * mean ||pi(s) - a||^2
// over the demonstration part of each batch, lambda decayed linearly.
// Actions inside the networks are normalised to [-1, 1].

#include <Eigen/Core>
#include <limits>
#include <random>
#include <vector>

#include "learn/mlp.h"
#include "learn/replay.h"

namespace agrl::learn {

struct AgentConfig {
  std::vector<int> hidden = {100, 100, 100};  ///< the paper: 3 x 100 ReLU
  float actor_lr = 3e-4f, critic_lr = 3e-4f;
  float gamma = 0.99f;
  float tau = 0.005f;  ///< soft target update
  float bc_lambda_start = 0.8f, bc_lambda_end = 0.1f;
  long long bc_decay_updates = 30000;
  /// Updates that train only the critic first, so that the actor does not
  /// follow a random Q away from its behaviour-cloned start.
  long long critic_warmup = 1000;
  /// Scale the actor's Q term by 1 / mean |Q| (as TD3+BC does): the balance
  /// with the cloning term then does not depend on the reward's scale.
  bool normalize_q = false;
  /// L2 penalty on the (normalised) actions in the actor loss, as in the
  /// DDPG of HER: keeps tanh out of saturation.
  float action_l2 = 0.0f;
  /// The Q-filter of Nair et al. (2018): clone a demonstration's action only
  /// where the critic values it above the policy's own, Q(s, a_demo) >
  /// Q(s, pi(s)), so that the cloning term neither holds back a policy that
  /// has outgrown the demonstrations nor lets one that drifts below them go.
  bool q_filter = false;
  /// Critic targets are clipped to this (Trainer: the MDP's value_max()).
  float q_max = std::numeric_limits<float>::infinity();
  /// TD3 (Fujimoto et al. 2018) on top of DDPG: two critics and the smaller
  /// of their targets (against DDPG's overestimation), target policy
  /// smoothing (Gaussian noise, clipped, on the target action) and an actor
  /// update every `policy_delay` critic updates. Off: the paper's DDPG.
  bool twin_critics = false;
  float target_noise = 0.2f, target_noise_clip = 0.5f;  ///< normalised action units
  int policy_delay = 1;
  /// Running observation normalisation of the first `normalize_obs` inputs
  /// (the env's observation; the one-hot q is left as it is); 0: off.
  int normalize_obs = 0;
};

/// Running mean and standard deviation of the observations (Welford, in
/// double), applied as (x - mean) / max(std, 1e-2) clipped to +-5. The
/// trainer updates it with the states it collects; evaluation only reads
/// it. Saved in checkpoints and resumed bit for bit.
class ObsNorm {
 public:
  explicit ObsNorm(int dims = 0);
  int dims() const { return static_cast<int>(mean_.size()); }
  void Update(const float* x);
  /// out[i] = normalised x[i] for i < dims, x[i] for dims <= i < size
  /// (out may be x).
  void Apply(const float* x, float* out, int size) const;
  /// Normalises the first dims rows of every column in place.
  void ApplyColumns(Eigen::MatrixXf* m) const;
  double count() const { return count_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& m2() const { return m2_; }
  void Restore(double count, const Eigen::VectorXd& mean, const Eigen::VectorXd& m2);

 private:
  void Refresh();
  double count_ = 0;
  Eigen::VectorXd mean_, m2_;
  Eigen::VectorXf shift_, scale_;  // cached: out = (x - shift) * scale
};

struct Losses {
  float critic = 0, actor = 0, bc = 0;
  bool actor_step = false;  ///< this update trained the actor (not critic-only or delayed)
};

class Agent {
 public:
  Agent(int obs_size, int action_size, const AgentConfig& config, uint64_t seed);

  /// pi(s) in [-1, 1]^action_size; no allocation.
  void Act(const float* obs, float* action) const;
  /// One update on `batch` whose last `num_demo` columns come from
  /// demonstrations; writes the TD errors (one per column).
  Losses Update(Batch& batch, int num_demo, Eigen::VectorXf* td);
  /// One behaviour-cloning step (Adam on mean ||pi(s) - a||^2).
  float CloneStep(const Batch& demos);
  float lambda() const;
  /// Targets = the current networks (after behaviour cloning).
  void SyncTargets() {
    actor_target.params() = actor.params();
    critic_target.params() = critic.params();
    critic2_target.params() = critic2.params();
  }
  long long updates() const { return updates_; }
  /// Updates that trained the actor (the cloning weight follows these).
  long long actor_updates() const;
  bool finite() const;

  Mlp actor, critic, actor_target, critic_target;
  Adam actor_opt, critic_opt;
  Mlp critic2, critic2_target;  ///< TD3's second critic (unused, and size 1, without twin_critics)
  Adam critic2_opt;
  std::mt19937_64 noise_rng;  ///< target policy smoothing
  AgentConfig config;
  long long updates_ = 0;
  ObsNorm norm;

 private:
  mutable Eigen::VectorXf act_in_;  // Act's normalised input
  int obs_size_, action_size_;
  Eigen::MatrixXf sa_, sa_next_, dq_, dx_, da_, smoothing_, a_next_, diff_, clone_obs_;
  Eigen::VectorXf g_actor_, g_critic_, g_critic2_, y_, q_, q2_, q_pi_, q_batch_, bc_weight_;
};

}  // namespace agrl::learn
