#include "learn/trainer.h"

#include <chrono>
#include <cmath>

#include "fsa/internal/check.h"
#include "fsa/robustness.h"

namespace agrl::learn {

TrainConfig Preset(const std::string& name) {
  TrainConfig c;
  c.preset = name;
  if (name == "paper") {
    c.episodes_per_cycle = 5;
    c.updates_per_cycle = 10;
    c.eval_every = 25000;
    c.total_steps = 1000000;
    c.bc_updates = 2000;
  } else {
    // fast: an update per env step collected (the paper: 10 per 5 episodes,
    // i.e. 0.02), after every 5 episodes.
    c.episodes_per_cycle = 5;
    c.updates_per_cycle = 0;
    c.updates_per_step = 1.0;
    c.eval_every = 10000;
    c.total_steps = 150000;
    c.bc_updates = 3000;
  }
  return c;
}

EvalResult Evaluate(Mdp& mdp, const Agent& agent, fsa::Formula phi, int episodes, uint64_t seed,
                    int hold_q, const std::function<void(int, int, const Mdp&)>& on_step) {
  const Env& env = mdp.env();
  const int nf = static_cast<int>(env.feature_names().size());
  fsa::RobustnessEvaluator rob(phi, env.feature_names());
  std::vector<float> obs(mdp.observation_size()), a(mdp.action_size());
  std::vector<double> act(mdp.action_size()), f(nf);
  EvalResult r;
  r.episodes = episodes;
  double sum = 0, sum2 = 0, steps_sum = 0;
  int successes = 0;
  std::vector<double> obs_d(mdp.observation_size());
  for (int e = 0; e < episodes; ++e) {
    mdp.HoldQ(hold_q);
    mdp.Reset(seed + static_cast<uint64_t>(e), false);
    std::vector<std::vector<double>> rows;
    env.Features(f.data());
    rows.push_back(f);
    if (on_step) on_step(e, 0, mdp);
    int steps = 0;
    bool success = false;
    for (int t = 0; t < env.horizon(); ++t) {
      mdp.Observe(obs_d.data());
      for (size_t k = 0; k < obs.size(); ++k) obs[k] = static_cast<float>(obs_d[k]);
      agent.Act(obs.data(), a.data());
      for (size_t k = 0; k < act.size(); ++k) act[k] = a[k] * mdp.action_limit();
      Transition tr = mdp.Step(act.data());
      ++steps;
      env.Features(f.data());
      rows.push_back(f);
      if (on_step) on_step(e, steps, mdp);
      if (tr.success) success = true;
      if (tr.done) break;
    }
    mdp.HoldQ(-1);
    Eigen::MatrixXd m(static_cast<int>(rows.size()), nf);
    for (size_t i = 0; i < rows.size(); ++i)
      for (int k = 0; k < nf; ++k) m(static_cast<int>(i), k) = rows[i][k];
    double rho = rob.Robustness(fsa::Trace(env.feature_names(), m));
    sum += rho;
    sum2 += rho * rho;
    if (success) ++successes, steps_sum += steps;
  }
  r.success_rate = static_cast<double>(successes) / std::max(1, episodes);
  r.steps_to_finish_mean = successes > 0 ? steps_sum / successes : mdp.env().horizon();
  r.robustness_mean = sum / std::max(1, episodes);
  r.robustness_std = std::sqrt(std::max(0.0, sum2 / std::max(1, episodes) - r.robustness_mean * r.robustness_mean));
  return r;
}

Trainer::Trainer(Mdp& mdp, fsa::Formula phi, const TrainConfig& c, std::vector<DemoTransition> demos)
    : mdp_(mdp), phi_(phi), c_(c), agent_(mdp.observation_size(), mdp.action_size(), c.agent, c.seed),
      replay_(c.replay_capacity, mdp.observation_size(), mdp.action_size(), c.prioritized, c.per_alpha),
      demos_(std::max<int>(1, static_cast<int>(demos.size())), mdp.observation_size(), mdp.action_size(), false),
      rng_(c.seed * 7919 + 17) {
  for (const DemoTransition& d : demos)
    demos_.Add(d.obs.data(), d.action.data(), d.reward, d.next_obs.data(), d.terminal);
  if (demos.empty()) c_.batch_demo = 0;
  batch_.Resize(mdp.observation_size(), mdp.action_size(), c_.batch_interaction + c_.batch_demo);
  demo_batch_.Resize(mdp.observation_size(), mdp.action_size(), 64);
  obs_.resize(mdp.observation_size());
  next_obs_.resize(mdp.observation_size());
  act_.resize(mdp.action_size());
  act_env_.resize(mdp.action_size());
}

void Trainer::Explore(int episodes) {
  std::normal_distribution<float> noise(0.0f, static_cast<float>(c_.exploration_noise));
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  std::vector<double> o(mdp_.observation_size());
  for (int e = 0; e < episodes; ++e) {
    mdp_.Reset(c_.seed * 1000003 + static_cast<uint64_t>(episodes_++), c_.curriculum);
    mdp_.Observe(o.data());
    for (size_t k = 0; k < obs_.size(); ++k) obs_[k] = static_cast<float>(o[k]);
    for (int t = 0; t < mdp_.env().horizon(); ++t) {
      if (env_steps_ < c_.warmup_steps && demos_.size() <= 1) {
        for (float& a : act_) a = uniform(rng_);
      } else {
        agent_.Act(obs_.data(), act_.data());
        for (float& a : act_) a = std::clamp(a + noise(rng_), -1.0f, 1.0f);
      }
      for (size_t k = 0; k < act_.size(); ++k) act_env_[k] = act_[k] * mdp_.action_limit();
      Transition tr = mdp_.Step(act_env_.data());
      ++env_steps_;
      mdp_.Observe(o.data());
      for (size_t k = 0; k < next_obs_.size(); ++k) next_obs_[k] = static_cast<float>(o[k]);
      replay_.Add(obs_.data(), act_.data(), static_cast<float>(tr.reward), next_obs_.data(), tr.terminal);
      obs_.swap(next_obs_);
      if (tr.done) break;
    }
  }
}

void Trainer::UpdateRound(long long steps_collected) {
  if (replay_.size() < c_.batch_interaction) return;
  const long long updates = c_.updates_per_step > 0
                                ? std::llround(c_.updates_per_step * static_cast<double>(steps_collected))
                                : c_.updates_per_cycle;
  double progress = static_cast<double>(env_steps_) / static_cast<double>(std::max<long long>(1, c_.total_steps));
  double beta = c_.per_beta_start + (1.0 - c_.per_beta_start) * std::min(1.0, progress);
  for (long long u = 0; u < updates; ++u) {
    replay_.Sample(rng_, c_.batch_interaction, 0, beta, &batch_);
    if (c_.batch_demo > 0) {
      demos_.Sample(rng_, c_.batch_demo, c_.batch_interaction, 0.0, &batch_);
      for (int k = 0; k < c_.batch_demo; ++k) batch_.weights[c_.batch_interaction + k] = 1.0f;
    }
    last_ = agent_.Update(batch_, c_.batch_demo, &td_);
    replay_.UpdatePriorities(batch_.indices, td_, 0, c_.batch_interaction);
  }
}

EvalResult Trainer::Run(const std::function<void(const ProgressRow&)>& on_eval,
                        const std::function<bool()>& stop) {
  auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  // Behaviour cloning on the demonstrations first.
  if (demos_.size() > 1 && c_.bc_updates > 0) {
    for (int u = 0; u < c_.bc_updates; ++u) {
      demos_.Sample(rng_, 64, 0, 0.0, &demo_batch_);
      agent_.CloneStep(demo_batch_);
    }
    agent_.SyncTargets();
  }
  auto evaluate = [&] {
    ProgressRow row;
    row.env_steps = env_steps_;
    row.updates = agent_.updates();
    row.episodes = episodes_;
    row.eval = Evaluate(mdp_, agent_, phi_, c_.eval_episodes, 900000 + c_.seed * 1000);
    row.seconds = seconds();
    row.losses = last_;
    if (on_eval) on_eval(row);
    return row.eval;
  };
  EvalResult last = evaluate();
  long long next_eval = c_.eval_every;
  while (env_steps_ < c_.total_steps && !(stop && stop())) {
    long long before = env_steps_;
    Explore(c_.episodes_per_cycle);
    UpdateRound(env_steps_ - before);
    if (!agent_.finite())
      throw std::runtime_error("training diverged: a network parameter is NaN or infinite after update " +
                               std::to_string(agent_.updates()));
    if (env_steps_ >= next_eval) {
      last = evaluate();
      next_eval += c_.eval_every;
    }
  }
  if (next_eval - c_.eval_every != env_steps_) last = evaluate();
  return last;
}

}  // namespace agrl::learn
