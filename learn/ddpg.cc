#include "learn/ddpg.h"

#include <algorithm>
#include <cmath>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "base/seeds.h"

namespace agrl::learn {
namespace {
std::vector<int> Sizes(int in, const std::vector<int>& hidden, int out) {
  std::vector<int> s = {in};
  s.insert(s.end(), hidden.begin(), hidden.end());
  s.push_back(out);
  return s;
}
std::mt19937_64& Seeded(std::mt19937_64& rng) { return rng; }
}  // namespace

Agent::Agent(int o, int a, const AgentConfig& c, uint64_t seed)
    : actor([&] {
        std::mt19937_64 rng(base::SeedFor(base::Stream::kActorInit, seed));
        return Mlp(Sizes(o, c.hidden, a), Output::kTanh, Seeded(rng), 0.1f);
      }()),
      critic([&] {
        std::mt19937_64 rng(base::SeedFor(base::Stream::kCriticInit, seed));
        return Mlp(Sizes(o + a, c.hidden, 1), Output::kLinear, Seeded(rng), 0.1f);
      }()),
      actor_target(actor),
      critic_target(critic),
      actor_opt(actor.num_params(), c.actor_lr),
      critic_opt(critic.num_params(), c.critic_lr),
      critic2([&] {
        std::mt19937_64 rng(base::SeedFor(base::Stream::kCritic2Init, seed));
        return c.twin_critics ? Mlp(Sizes(o + a, c.hidden, 1), Output::kLinear, rng, 0.1f)
                              : Mlp({1, 1}, Output::kLinear, rng, 0.1f);
      }()),
      critic2_target(critic2),
      critic2_opt(critic2.num_params(), c.critic_lr),
      noise_rng(base::SeedFor(base::Stream::kExplorationNoise, seed)),
      config(c),
      norm(std::min(c.normalize_obs, o)),
      obs_size_(o),
      action_size_(a) {
  act_in_.setZero(o);
  g_actor_.setZero(actor.num_params());
  g_critic_.setZero(critic.num_params());
  g_critic2_.setZero(critic2.num_params());
}

ObsNorm::ObsNorm(int dims) : mean_(Eigen::VectorXd::Zero(dims)), m2_(Eigen::VectorXd::Zero(dims)) {
  Refresh();
}

void ObsNorm::Update(const float* x) {
  if (mean_.size() == 0) return;
  count_ += 1;
  for (int i = 0; i < mean_.size(); ++i) {
    const double d = x[i] - mean_[i];
    mean_[i] += d / count_;
    m2_[i] += d * (x[i] - mean_[i]);
  }
  Refresh();
}

void ObsNorm::Refresh() {
  shift_.resize(mean_.size());
  scale_.resize(mean_.size());
  for (int i = 0; i < mean_.size(); ++i) {
    const double var = count_ > 1 ? m2_[i] / count_ : 1.0;
    shift_[i] = static_cast<float>(mean_[i]);
    scale_[i] = static_cast<float>(1.0 / std::max(std::sqrt(var), 1e-2));
  }
}

void ObsNorm::Apply(const float* x, float* out, int size) const {
  const int d = dims();
  for (int i = 0; i < d; ++i) out[i] = std::clamp((x[i] - shift_[i]) * scale_[i], -5.0f, 5.0f);
  for (int i = d; i < size; ++i) out[i] = x[i];
}

void ObsNorm::ApplyColumns(Eigen::MatrixXf* m) const {
  if (dims() == 0) return;
  for (int c = 0; c < m->cols(); ++c) Apply(m->col(c).data(), m->col(c).data(), dims());
}

void ObsNorm::Restore(double count, const Eigen::VectorXd& mean, const Eigen::VectorXd& m2) {
  count_ = count;
  mean_ = mean;
  m2_ = m2;
  Refresh();
}

void Agent::Act(const float* obs, float* action) const {
  if (norm.dims() == 0) return actor.Predict(obs, action);
  norm.Apply(obs, act_in_.data(), obs_size_);
  actor.Predict(act_in_.data(), action);
}

long long Agent::actor_updates() const {
  // Updates u in [critic_warmup, updates_) with u % policy_delay == 0.
  const long long d = std::max(1, config.policy_delay), w = config.critic_warmup;
  if (updates_ <= w) return 0;
  auto upto = [d](long long n) {
    return n <= 0 ? 0 : (n - 1) / d + 1;
  };  // multiples of d in [0, n)
  return upto(updates_) - upto(w);
}

float Agent::lambda() const {
  double f = std::min(
      1.0, static_cast<double>(actor_updates()) / std::max<long long>(1, config.bc_decay_updates));
  return static_cast<float>(config.bc_lambda_start +
                            f * (config.bc_lambda_end - config.bc_lambda_start));
}

// Subnormal floats (Adam's second moments of tiny gradients) are 100 times
// slower on x86: flush them to zero (the same on every run).
void FlushDenormals() {
#if defined(__SSE__)
  _mm_setcsr(_mm_getcsr() | 0x8040);  // FTZ | DAZ
#endif
}

Losses Agent::Update(Batch& b, int num_demo, Eigen::VectorXf* td) {
  FlushDenormals();
  const int n = static_cast<int>(b.obs.cols());
  Losses L;
  norm.ApplyColumns(&b.obs);
  norm.ApplyColumns(&b.next_obs);
  // Critic: y = R + discount * Q'(s', pi'(s')), clipped to q_max (R, discount:
  // the n-step return and gamma^n, or 0 at a terminal);
  // TD3: the smaller of two target critics at a smoothed target action.
  a_next_ = actor_target.Forward(b.next_obs);
  Eigen::MatrixXf& a_next = a_next_;
  if (config.twin_critics && config.target_noise > 0) {
    std::normal_distribution<float> gauss(0.0f, config.target_noise);
    smoothing_.resize(a_next.rows(), a_next.cols());
    for (int k = 0; k < smoothing_.size(); ++k)
      smoothing_.data()[k] =
          std::clamp(gauss(noise_rng), -config.target_noise_clip, config.target_noise_clip);
    a_next = (a_next + smoothing_).cwiseMax(-1.0f).cwiseMin(1.0f);
  }
  sa_next_.resize(obs_size_ + action_size_, n);
  sa_next_.topRows(obs_size_) = b.next_obs;
  sa_next_.bottomRows(action_size_) = a_next;
  y_ = critic_target.Forward(sa_next_).row(0).transpose();
  if (config.twin_critics) y_ = y_.cwiseMin(critic2_target.Forward(sa_next_).row(0).transpose());
  y_ = (b.rewards + b.discount.cwiseProduct(y_)).cwiseMin(config.q_max);
  sa_.resize(obs_size_ + action_size_, n);
  sa_.topRows(obs_size_) = b.obs;
  sa_.bottomRows(action_size_) = b.actions;
  q_ = critic.Forward(sa_).row(0).transpose();
  *td = q_ - y_;
  L.critic = b.weights.cwiseProduct(td->cwiseProduct(*td)).sum() / n;
  dq_.resize(1, n);
  dq_.row(0) = (2.0f / n) * b.weights.cwiseProduct(*td).transpose();
  g_critic_.setZero();
  critic.Backward(dq_, &g_critic_);
  critic_opt.Step(&critic.params(), g_critic_);
  if (config.twin_critics) {
    q2_ = critic2.Forward(sa_).row(0).transpose() - y_;
    dq_.row(0) = (2.0f / n) * b.weights.cwiseProduct(q2_).transpose();
    g_critic2_.setZero();
    critic2.Backward(dq_, &g_critic2_);
    critic2_opt.Step(&critic2.params(), g_critic2_);
    SoftUpdate(critic2.params(), config.tau, &critic2_target.params());
  }

  if (updates_ < config.critic_warmup || (updates_ % std::max(1, config.policy_delay)) != 0) {
    SoftUpdate(critic.params(), config.tau, &critic_target.params());
    ++updates_;
    return L;
  }
  L.actor_step = true;
  // Q-filter: the updated critic's value of the batch's own actions (sa_
  // still holds them), before the forward pass the actor's gradient uses;
  // over the whole batch, as a batch of another width would resize the
  // network's buffers.
  const bool filter = config.q_filter && num_demo > 0;
  if (filter) q_batch_ = critic.Forward(sa_).row(0).transpose();
  // Actor: -mean Q(s, pi(s)) / scale + lambda * BC on the demonstration columns.
  const Eigen::MatrixXf& a_pi = actor.Forward(b.obs);
  sa_.bottomRows(action_size_) = a_pi;
  q_pi_ = critic.Forward(sa_).row(0).transpose();
  float scale = config.normalize_q ? std::max(1e-3f, q_pi_.cwiseAbs().mean()) : 1.0f;
  L.actor = -q_pi_.mean() / scale;
  dq_.setConstant(-1.0f / (n * scale));
  critic.Backward(dq_, nullptr, &dx_);
  da_ = dx_.bottomRows(action_size_);
  if (config.action_l2 > 0) da_ += (2.0f * config.action_l2 / n) * a_pi;
  if (num_demo > 0) {
    // Over the demonstration columns in their own automaton state (all of
    // them without counterfactual experience).
    float lam = lambda();
    diff_.resize(action_size_, num_demo);
    diff_.noalias() = a_pi.rightCols(num_demo) - b.actions.rightCols(num_demo);
    bc_weight_ = b.bc_mask.tail(num_demo);
    if (filter)
      for (int k = 0; k < num_demo; ++k)
        if (!(q_batch_[n - num_demo + k] > q_pi_[n - num_demo + k])) bc_weight_[k] = 0.0f;
    const float own = bc_weight_.sum();
    if (own > 0) {
      diff_ *= bc_weight_.asDiagonal();
      L.bc = diff_.squaredNorm() / own;
      da_.rightCols(num_demo) += (2.0f * lam / own) * diff_;
    }
  }
  g_actor_.setZero();
  actor.Backward(da_, &g_actor_);
  actor_opt.Step(&actor.params(), g_actor_);

  SoftUpdate(actor.params(), config.tau, &actor_target.params());
  SoftUpdate(critic.params(), config.tau, &critic_target.params());
  ++updates_;
  return L;
}

float Agent::CloneStep(const Batch& d) {
  FlushDenormals();
  const int n = static_cast<int>(d.obs.cols());
  const Eigen::MatrixXf* in = &d.obs;
  if (norm.dims() > 0) {  // the batch is const: a normalised copy
    clone_obs_ = d.obs;
    norm.ApplyColumns(&clone_obs_);
    in = &clone_obs_;
  }
  const Eigen::MatrixXf& a = actor.Forward(*in);
  diff_.resize(a.rows(), n);
  diff_.noalias() = a - d.actions;
  const float loss = diff_.squaredNorm() / static_cast<float>(n);
  diff_ *= 2.0f / static_cast<float>(n);
  g_actor_.setZero();
  actor.Backward(diff_, &g_actor_);
  actor_opt.Step(&actor.params(), g_actor_);
  return loss;
}

bool Agent::finite() const {
  return actor.params().allFinite() && critic.params().allFinite() && critic2.params().allFinite();
}

}  // namespace agrl::learn
