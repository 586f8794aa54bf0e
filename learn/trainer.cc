#include "learn/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "base/check.h"
#include "base/seeds.h"
#include "fsa/robustness.h"

namespace agrl::learn {
namespace {
AgentConfig ForMdp(AgentConfig a, const TrainConfig& c, const Mdp& mdp) {
  a.q_max = std::min(a.q_max, static_cast<float>(mdp.value_max()));
  a.normalize_obs = c.normalize_obs ? mdp.env().observation_size() : 0;
  return a;
}
}  // namespace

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
    // i.e. 0.02), after every 5 episodes, with TD3's twin critics, target
    // smoothing and delayed actor updates, Q-normalised actor loss (TD3+BC),
    // uniform replay, faster targets and critic, more exploration
    // (docs/learning.md, "Choices the code makes").
    c.episodes_per_cycle = 5;
    c.updates_per_cycle = 0;
    c.updates_per_step = 1.0;
    c.eval_every = 10000;
    c.total_steps = 150000;
    c.bc_updates = 3000;
    c.prioritized = false;
    c.exploration_noise = 0.4;
    c.agent.twin_critics = true;
    c.agent.policy_delay = 2;
    c.agent.normalize_q = true;
    c.agent.tau = 0.02f;
    c.agent.critic_lr = 1e-3f;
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
  r.horizon = env.horizon();
  double sum = 0, sum2 = 0, steps_sum = 0, all_sum = 0;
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
    EpisodeOutcome o;
    o.steps = steps;
    o.success = success;
    o.terminated = !success && steps < env.horizon();
    o.q = mdp.q();
    o.robustness = rho;
    r.outcomes.push_back(o);
    sum += rho;
    sum2 += rho * rho;
    if (success) ++successes, steps_sum += steps;
    all_sum += success ? steps : env.horizon();
  }
  r.success_rate = static_cast<double>(successes) / std::max(1, episodes);
  r.steps_to_finish_mean = successes > 0 ? steps_sum / successes : mdp.env().horizon();
  r.steps_all_mean = all_sum / std::max(1, episodes);
  r.robustness_mean = sum / std::max(1, episodes);
  r.robustness_std = std::sqrt(
      std::max(0.0, sum2 / std::max(1, episodes) - r.robustness_mean * r.robustness_mean));
  return r;
}

Trainer::Trainer(Mdp& mdp, fsa::Formula phi, const TrainConfig& c,
                 std::vector<DemoTransition> demos)
    : mdp_(mdp),
      phi_(phi),
      c_(c),
      agent_(mdp.observation_size(), mdp.action_size(), ForMdp(c.agent, c, mdp), c.seed),
      crm_model_(c.crm ? mdp.product() : nullptr),
      has_demos_(!demos.empty()),
      replay_(crm_model_ ? 1 : c.replay_capacity, mdp.observation_size(), mdp.action_size(),
              c.prioritized, c.per_alpha),
      demos_(crm_model_ ? 1 : std::max<int>(1, static_cast<int>(demos.size())),
             mdp.observation_size(), mdp.action_size(), false),
      rng_(base::SeedFor(base::Stream::kTrainer, c.seed)) {
  // The observation normaliser starts from the demonstrations' states, so
  // that behaviour cloning and RL see the same inputs.
  if (agent_.norm.dims() > 0)
    for (const DemoTransition& d : demos) agent_.norm.Update(d.obs.data());
  if (crm_model_ != nullptr) {
    crm_replay_ =
        std::make_unique<CounterfactualBuffer>(c.replay_capacity, *crm_model_, mdp.action_size(),
                                               c.n_step, c.agent.gamma, c.prioritized, c.per_alpha);
    crm_demos_ = std::make_unique<CounterfactualBuffer>(
        std::max<int>(1, static_cast<int>(demos.size())), *crm_model_, mdp.action_size(), c.n_step,
        c.agent.gamma, false);
    const size_t atoms = static_cast<size_t>(crm_demos_->atom_rho.rows());
    for (size_t i = 0; i < demos.size(); ++i) {
      const DemoTransition& d = demos[i];
      AGRL_CHECK(d.atom_rho.size() == atoms,
                 "counterfactual experience: a demonstration transition has no atom robustness");
      const bool end = d.terminal || i + 1 == demos.size() || demos[i + 1].obs != d.next_obs;
      crm_demos_->Add(d.obs.data(), d.action.data(), d.next_obs.data(),
                      {d.letter, d.atom_rho.data(), false}, d.q, end);
    }
    demos.clear();
    relabeller_ = c.relabel > 0 ? mdp.env().relabeller() : nullptr;
  }
  if (relabeller_ != nullptr) {
    const int horizon = mdp.env().horizon(), env_obs = crm_model_->env_obs_size;
    relabel_atoms_ = std::make_unique<fsa::AtomEvaluator>(crm_model_->automaton->atoms(),
                                                          mdp.env().feature_names());
    relabel_states_.resize(static_cast<size_t>(relabeller_->state_size()) * (horizon + 1));
    relabel_centres_.resize(static_cast<size_t>(relabeller_->centres_size()));
    relabel_moved_.resize(relabel_centres_.size());
    relabel_obs_.resize(static_cast<size_t>(mdp.env().observation_size()));
    relabel_features_.resize(mdp.env().feature_names().size());
    relabel_rho_.resize(relabel_atoms_->num_atoms() + 1);
    relabel_prev_.resize(static_cast<size_t>(env_obs));
    relabel_next_.resize(static_cast<size_t>(env_obs));
    relabel_actions_.resize(mdp.action_size(), horizon);
  }
  // Demonstrations as episodes: one ends at a terminal transition or where
  // the next transition does not start from this one's next state.
  Episode e;
  e.obs.resize(mdp.observation_size(), static_cast<int>(demos.size()) + 1);
  e.actions.resize(mdp.action_size(), static_cast<int>(demos.size()));
  for (size_t i = 0; i < demos.size(); ++i) {
    const DemoTransition& d = demos[i];
    e.obs.col(e.length) = Eigen::Map<const Eigen::VectorXf>(d.obs.data(), e.obs.rows());
    e.actions.col(e.length) = Eigen::Map<const Eigen::VectorXf>(d.action.data(), e.actions.rows());
    e.rewards.push_back(d.reward);
    ++e.length;
    if (d.terminal || i + 1 == demos.size() || demos[i + 1].obs != d.next_obs) {
      e.obs.col(e.length) = Eigen::Map<const Eigen::VectorXf>(d.next_obs.data(), e.obs.rows());
      e.terminal = d.terminal;
      AddEpisode(e, &demos_);
      e.length = 0;
      e.rewards.clear();
    }
  }
  if (!has_demos_) c_.batch_demo = 0;
  batch_.Resize(mdp.observation_size(), mdp.action_size(), c_.batch_interaction + c_.batch_demo);
  demo_batch_.Resize(mdp.observation_size(), mdp.action_size(), 64);
  obs_.resize(mdp.observation_size());
  act_.resize(mdp.action_size());
  act_env_.resize(mdp.action_size());
  obs_d_.resize(mdp.observation_size());
  episode_.obs.resize(mdp.observation_size(), mdp.env().horizon() + 1);
  episode_.actions.resize(mdp.action_size(), mdp.env().horizon());
  episode_.rewards.resize(mdp.env().horizon());
}

void NStepReturns(const float* rewards, int length, bool terminal, int n, float gamma,
                  float* returns, float* discounts, int* spans) {
  n = std::max(1, n);
  for (int t = 0; t < length; ++t) {
    const int m = std::min(n, length - t);
    float ret = 0, g = 1;
    for (int k = 0; k < m; ++k, g *= gamma) ret += g * rewards[t + k];
    returns[t] = ret;
    discounts[t] = t + m == length && terminal ? 0.0f : g;
    spans[t] = m;
  }
}

void Trainer::AddEpisode(const Episode& e, ReplayBuffer* buffer) {
  returns_.resize(e.rewards.size());
  discounts_.resize(e.rewards.size());
  spans_.resize(e.rewards.size());
  NStepReturns(e.rewards.data(), e.length, e.terminal, c_.n_step, c_.agent.gamma, returns_.data(),
               discounts_.data(), spans_.data());
  for (int t = 0; t < e.length; ++t)
    buffer->Add(e.obs.col(t).data(), e.actions.col(t).data(), returns_[t],
                e.obs.col(t + spans_[t]).data(), discounts_[t]);
}

void Trainer::Explore(int episodes) {
  // Distributions live for one call: Explore runs whole cycles, and a
  // checkpoint (between cycles) then holds the generator's full state.
  std::normal_distribution<float> noise(0.0f, static_cast<float>(c_.exploration_noise));
  std::normal_distribution<float> unit(0.0f, 1.0f);
  const bool white = c_.noise_theta >= 1.0;
  const float keep = static_cast<float>(1.0 - c_.noise_theta);
  const float fresh = std::sqrt(1.0f - keep * keep);
  const float sigma = static_cast<float>(c_.exploration_noise);
  const float warm_sigma = static_cast<float>(c_.warmup_noise);
  std::vector<double>& o = obs_d_;
  noise_state_.resize(act_.size());
  prev_obs_.resize(obs_.size());
  for (int e = 0; e < episodes; ++e) {
    mdp_.Reset(
        base::SeedFor(base::Stream::kTrainEpisode, c_.seed, static_cast<uint64_t>(episodes_++)),
        c_.curriculum);
    mdp_.Observe(o.data());
    for (size_t k = 0; k < obs_.size(); ++k) obs_[k] = static_cast<float>(o[k]);
    if (agent_.norm.dims() > 0) agent_.norm.Update(obs_.data());
    // A correlated process starts in its stationary distribution.
    if (!white)
      for (float& x : noise_state_) x = unit(rng_);
    Episode& ep = episode_;
    ep.length = 0;
    ep.terminal = false;
    ep.obs.col(0) = Eigen::Map<const Eigen::VectorXf>(obs_.data(), ep.obs.rows());
    if (relabeller_ != nullptr) {
      relabel_q0_ = mdp_.q();
      relabeller_->Centres(relabel_centres_.data());
      RecordForRelabelling(0);
    }
    int length = 0;
    bool world_terminated = false;
    for (int t = 0; t < mdp_.env().horizon(); ++t) {
      const bool warm = !has_demos_ && env_steps_ < c_.warmup_steps;
      if (white) {
        if (warm) {
          for (float& a : act_) a = std::clamp(warm_sigma * unit(rng_), -1.0f, 1.0f);
        } else {
          agent_.Act(obs_.data(), act_.data());
          for (float& a : act_) a = std::clamp(a + noise(rng_), -1.0f, 1.0f);
        }
      } else {
        for (float& x : noise_state_) x = keep * x + fresh * unit(rng_);
        if (warm) {
          for (size_t k = 0; k < act_.size(); ++k)
            act_[k] = std::clamp(warm_sigma * noise_state_[k], -1.0f, 1.0f);
        } else {
          agent_.Act(obs_.data(), act_.data());
          for (size_t k = 0; k < act_.size(); ++k)
            act_[k] = std::clamp(act_[k] + sigma * noise_state_[k], -1.0f, 1.0f);
        }
      }
      for (size_t k = 0; k < act_.size(); ++k) act_env_[k] = act_[k] * mdp_.action_limit();
      const int q_before = mdp_.q();
      if (crm_replay_) prev_obs_ = obs_;  // the row needs s as well as s'
      Transition tr = mdp_.Step(act_env_.data());
      ++env_steps_;
      mdp_.Observe(o.data());
      for (size_t k = 0; k < obs_.size(); ++k) obs_[k] = static_cast<float>(o[k]);
      if (agent_.norm.dims() > 0) agent_.norm.Update(obs_.data());
      if (!std::isfinite(tr.reward) ||
          !Eigen::Map<const Eigen::VectorXf>(obs_.data(), ep.obs.rows()).allFinite())
        throw std::runtime_error("the environment returned a NaN or infinite " +
                                 std::string(std::isfinite(tr.reward) ? "observation" : "reward") +
                                 " at env step " + std::to_string(env_steps_) +
                                 "; the last checkpoint holds the last good state");
      if (crm_replay_) {
        const bool last = tr.done || t + 1 == mdp_.env().horizon();
        const StepLabel label = mdp_.label();
        crm_replay_->Add(prev_obs_.data(), act_.data(), obs_.data(), label, q_before, last);
        if (relabeller_ != nullptr) {
          relabel_actions_.col(t) = Eigen::Map<const Eigen::VectorXf>(act_.data(), act_.size());
          RecordForRelabelling(t + 1);
          length = t + 1;
          world_terminated = label.world_terminated;
        }
        if (tr.done) break;
        continue;
      }
      ep.actions.col(t) = Eigen::Map<const Eigen::VectorXf>(act_.data(), ep.actions.rows());
      ep.obs.col(t + 1) = Eigen::Map<const Eigen::VectorXf>(obs_.data(), ep.obs.rows());
      ep.rewards[t] = static_cast<float>(tr.reward);
      ep.length = t + 1;
      ep.terminal = tr.terminal;
      if (tr.done) break;
    }
    if (!crm_replay_) AddEpisode(ep, &replay_);
    if (relabeller_ != nullptr && length > 0) {
      // floor(relabel) copies, and one more with the fractional part's odds.
      const double whole = std::floor(c_.relabel);
      int copies = static_cast<int>(whole);
      if (c_.relabel > whole &&
          std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < c_.relabel - whole)
        ++copies;
      for (int k = 0; k < copies; ++k) AddRelabelled(length, world_terminated);
    }
  }
}

void Trainer::RecordForRelabelling(int t) {
  relabeller_->RecordState(relabel_states_.data() +
                           static_cast<size_t>(t) * static_cast<size_t>(relabeller_->state_size()));
}

// The episode's rows again under proposed region centres: every state's
// observation and features recomputed, the letter and atom robustness
// from them, the automaton run from the episode's first state.
void Trainer::AddRelabelled(int length, bool world_terminated) {
  const int size = relabeller_->state_size();
  if (relabeller_->Propose(relabel_states_.data(), length + 1, relabel_centres_.data(), rng_,
                           relabel_moved_.data()) == 0)
    return;
  const fsa::Automaton& a = *crm_model_->automaton;
  auto relabel = [&](int t, std::vector<float>* obs, uint64_t* letter) {
    relabeller_->Relabel(relabel_states_.data() + static_cast<size_t>(t) * size,
                         relabel_moved_.data(), relabel_obs_.data(), relabel_features_.data());
    for (size_t k = 0; k < obs->size(); ++k) (*obs)[k] = static_cast<float>(relabel_obs_[k]);
    relabel_atoms_->Evaluate(relabel_features_.data(), relabel_rho_.data(), letter);
  };
  uint64_t letter = 0;
  relabel(0, &relabel_prev_, &letter);
  int q = relabel_q0_;
  for (int t = 0; t < length; ++t) {
    relabel(t + 1, &relabel_next_, &letter);
    const bool last = t + 1 == length;
    crm_replay_->Add(relabel_prev_.data(), relabel_actions_.col(t).data(), relabel_next_.data(),
                     {letter, relabel_rho_.data(), last && world_terminated}, q, last);
    q = a.Step(q, letter);
    std::swap(relabel_prev_, relabel_next_);
  }
  ++relabelled_;
}

void Trainer::UpdateRound(long long steps_collected) {
  if ((crm_replay_ ? crm_replay_->size() : replay_.size()) < c_.batch_interaction) return;
  if (!has_demos_ && env_steps_ < c_.warmup_steps) return;
  const long long updates =
      c_.updates_per_step > 0
          ? std::llround(c_.updates_per_step * static_cast<double>(steps_collected))
          : c_.updates_per_cycle;
  const long long span = c_.schedule_steps > 0 ? c_.schedule_steps : c_.total_steps;
  double progress = static_cast<double>(env_steps_) / static_cast<double>(std::max(1LL, span));
  double beta = c_.per_beta_start + (1.0 - c_.per_beta_start) * std::min(1.0, progress);
  if (c_.lr_end != 1.0) {  // a function of env_steps_ alone, so resume is exact
    const float f = static_cast<float>(1.0 - (1.0 - c_.lr_end) * std::min(1.0, progress));
    agent_.actor_opt.lr = f * c_.agent.actor_lr;
    agent_.critic_opt.lr = agent_.critic2_opt.lr = f * c_.agent.critic_lr;
  }
  for (long long u = 0; u < updates; ++u) {
    if (crm_replay_)
      crm_replay_->Sample(rng_, c_.batch_interaction, 0, beta, &batch_);
    else
      replay_.Sample(rng_, c_.batch_interaction, 0, beta, &batch_);
    if (c_.batch_demo > 0) {
      if (crm_demos_)
        crm_demos_->Sample(rng_, c_.batch_demo, c_.batch_interaction, 0.0, &batch_);
      else
        demos_.Sample(rng_, c_.batch_demo, c_.batch_interaction, 0.0, &batch_);
      for (int k = 0; k < c_.batch_demo; ++k) batch_.weights[c_.batch_interaction + k] = 1.0f;
    }
    const Losses l = agent_.Update(batch_, c_.batch_demo, &td_);
    // progress.csv reports the last actor and cloning losses, not the 0 of
    // a critic-only or delayed update.
    last_.critic = l.critic;
    if (l.actor_step) {
      last_.actor = l.actor;
      last_.bc = l.bc;
    }
    if (crm_replay_)
      crm_replay_->UpdatePriorities(batch_.indices, td_, 0, c_.batch_interaction);
    else
      replay_.UpdatePriorities(batch_.indices, td_, 0, c_.batch_interaction);
  }
}

std::vector<DemoTransition> QAppendedDemo(const fsa::Automaton& a, const ProductOptions& o,
                                          const std::vector<std::string>& names,
                                          const Eigen::MatrixXd& obs,
                                          const Eigen::MatrixXd& actions,
                                          const Eigen::MatrixXd& features, double limit) {
  AGRL_CHECK(obs.rows() == actions.rows() + 1 && features.rows() == obs.rows(),
             "a demonstration has one more state than actions");
  fsa::AtomEvaluator atoms(a.atoms(), names);
  std::vector<double> rho(a.atoms().size() + 1), row(static_cast<size_t>(features.cols()));
  const int no = static_cast<int>(obs.cols()), nq = a.num_states();
  std::vector<int> q(static_cast<size_t>(obs.rows()));
  std::vector<uint64_t> letters(static_cast<size_t>(obs.rows()));
  std::vector<std::vector<double>> rhos(static_cast<size_t>(obs.rows()));
  int prev = a.initial();
  for (int t = 0; t < obs.rows(); ++t) {
    for (size_t k = 0; k < row.size(); ++k) row[k] = features(t, static_cast<int>(k));
    uint64_t letter = 0;
    atoms.Evaluate(row.data(), rho.data(), &letter);
    rhos[static_cast<size_t>(t)] = rho;
    letters[static_cast<size_t>(t)] = letter;
    prev = q[static_cast<size_t>(t)] = a.Step(prev, letter);
  }
  auto state = [&](int t) {
    std::vector<float> v(static_cast<size_t>(no + nq), 0.0f);
    for (int j = 0; j < no; ++j) v[static_cast<size_t>(j)] = static_cast<float>(obs(t, j));
    v[static_cast<size_t>(no + q[static_cast<size_t>(t)])] = 1.0f;
    return v;
  };
  std::vector<DemoTransition> out;
  for (int t = 0; t < actions.rows(); ++t) {
    const int qt = q[static_cast<size_t>(t)], qn = q[static_cast<size_t>(t + 1)];
    if (qt == a.final_state() || qt == a.trap_state()) break;  // the episode was over
    DemoTransition tr;
    tr.obs = state(t);
    tr.next_obs = state(t + 1);
    for (int j = 0; j < actions.cols(); ++j)
      tr.action.push_back(static_cast<float>(std::clamp(actions(t, j) / limit, -1.0, 1.0)));
    tr.reward = static_cast<float>(
        ProductReward(a, o, qt, qn, rhos[static_cast<size_t>(t + 1)].data(), false));
    tr.terminal = qn == a.final_state() || qn == a.trap_state();
    tr.letter = letters[static_cast<size_t>(t + 1)];
    tr.atom_rho = rhos[static_cast<size_t>(t + 1)];
    tr.q = qt;
    out.push_back(std::move(tr));
    if (out.back().terminal) break;
  }
  return out;
}

TrainerSnapshot Trainer::Snapshot(bool with_replay) const {
  TrainerSnapshot s;
  std::ostringstream rng;
  rng << rng_;
  s.rng = rng.str();
  s.env_steps = env_steps_;
  s.episodes = episodes_;
  s.next_eval = next_eval_;
  s.last_eval = last_eval_;
  s.started = started_;
  s.last = last_;
  if (crm_replay_) {
    const CounterfactualBuffer& b = *crm_replay_;
    const int n = with_replay ? b.size() : 0;
    s.crm = true;
    s.replay_head = b.head();
    s.max_priority = b.max_priority();
    s.replay_size = n;
    s.obs = b.obs.leftCols(n);
    s.next_obs = b.next_obs.leftCols(n);
    s.actions = b.actions.leftCols(n);
    s.atom_rho = b.atom_rho.leftCols(n);
    s.letters.assign(b.letters.begin(), b.letters.begin() + n);
    s.own_q.assign(b.own_q.begin(), b.own_q.begin() + n);
    s.flags.assign(b.flags.begin(), b.flags.begin() + n);
    if (b.prioritized())
      for (int i = 0; i < n; ++i) s.priorities.push_back(b.priority(i));
    return s;
  }
  s.replay_head = replay_.head();
  s.max_priority = replay_.max_priority();
  const int n = with_replay ? replay_.size() : 0;
  s.replay_size = n;
  s.obs = replay_.obs.leftCols(n);
  s.next_obs = replay_.next_obs.leftCols(n);
  s.actions = replay_.actions.leftCols(n);
  s.rewards = replay_.rewards.head(n);
  s.discount = replay_.discount.head(n);
  if (replay_.prioritized())
    for (int i = 0; i < n; ++i) s.priorities.push_back(replay_.priority(i));
  return s;
}

void Trainer::Restore(const TrainerSnapshot& s) {
  std::istringstream rng(s.rng);
  rng >> rng_;
  env_steps_ = s.env_steps;
  episodes_ = s.episodes;
  next_eval_ = s.next_eval;
  last_eval_ = s.last_eval;
  started_ = s.started;
  last_ = s.last;
  const int n = s.replay_size;
  AGRL_CHECK(s.crm == (crm_replay_ != nullptr),
             "the snapshot's replay is not of this trainer's kind (counterfactual or not)");
  if (crm_replay_) {
    CounterfactualBuffer& b = *crm_replay_;
    AGRL_CHECK(
        n <= b.capacity() && s.obs.rows() == b.obs.rows() && s.actions.rows() == b.actions.rows() &&
            s.atom_rho.rows() == b.atom_rho.rows() && s.letters.size() == static_cast<size_t>(n) &&
            s.own_q.size() == static_cast<size_t>(n) && s.flags.size() == static_cast<size_t>(n),
        "the snapshot's replay does not fit this trainer");
    b.obs.leftCols(n) = s.obs;
    b.next_obs.leftCols(n) = s.next_obs;
    b.actions.leftCols(n) = s.actions;
    b.atom_rho.leftCols(n) = s.atom_rho;
    std::copy(s.letters.begin(), s.letters.end(), b.letters.begin());
    std::copy(s.own_q.begin(), s.own_q.end(), b.own_q.begin());
    std::copy(s.flags.begin(), s.flags.end(), b.flags.begin());
    b.Restore(n, n == b.capacity() ? s.replay_head : n % b.capacity(), s.priorities,
              s.max_priority);
    return;
  }
  AGRL_CHECK(n <= replay_.capacity() && s.obs.rows() == replay_.obs.rows() &&
                 s.actions.rows() == replay_.actions.rows(),
             "the snapshot's replay does not fit this trainer");
  replay_.obs.leftCols(n) = s.obs;
  replay_.next_obs.leftCols(n) = s.next_obs;
  replay_.actions.leftCols(n) = s.actions;
  replay_.rewards.head(n) = s.rewards;
  replay_.discount.head(n) = s.discount;
  replay_.Restore(n, n == replay_.capacity() ? s.replay_head : n % replay_.capacity(), s.priorities,
                  s.max_priority);
}

EvalResult Trainer::Run(const std::function<void(const ProgressRow&)>& on_eval,
                        const std::function<bool()>& stop) {
  auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  auto evaluate = [&] {
    ProgressRow row;
    row.env_steps = env_steps_;
    row.updates = agent_.updates();
    row.episodes = episodes_;
    row.eval = Evaluate(mdp_, agent_, phi_, c_.eval_episodes,
                        base::SeedFor(base::Stream::kEvaluation, c_.seed));
    row.seconds = seconds();
    row.losses = last_;
    last_eval_ = env_steps_;
    if (on_eval) on_eval(row);
    return row.eval;
  };
  EvalResult last;
  if (!started_) {
    // Behaviour cloning on the demonstrations first.
    if ((crm_demos_ ? crm_demos_->size() : demos_.size()) > 1 && c_.bc_updates > 0) {
      for (int u = 0; u < c_.bc_updates; ++u) {
        if (crm_demos_)
          crm_demos_->Sample(rng_, 64, 0, 0.0, &demo_batch_, /*own_q=*/true);
        else
          demos_.Sample(rng_, 64, 0, 0.0, &demo_batch_);
        agent_.CloneStep(demo_batch_);
      }
      if (!agent_.finite())
        throw std::runtime_error(
            "behaviour cloning diverged: a network parameter is NaN or infinite after " +
            std::to_string(c_.bc_updates) +
            " cloning steps (check the demonstrations); nothing was checkpointed");
      agent_.SyncTargets();
    }
    started_ = true;
    next_eval_ = c_.eval_every;
    last = evaluate();
  }
  while (env_steps_ < c_.total_steps && !(stop && stop())) {
    long long before = env_steps_;
    Explore(c_.episodes_per_cycle);
    UpdateRound(env_steps_ - before);
    if (!agent_.finite() || !std::isfinite(last_.critic) || !std::isfinite(last_.actor))
      throw std::runtime_error(
          "training diverged: a loss or network parameter is NaN or infinite after update " +
          std::to_string(agent_.updates()) + "; the last checkpoint holds the last good state");
    if (env_steps_ >= next_eval_) {
      next_eval_ += c_.eval_every;  // before on_eval, which may checkpoint
      last = evaluate();
    }
  }
  if (env_steps_ >= c_.total_steps && last_eval_ != env_steps_) last = evaluate();
  return last;
}

}  // namespace agrl::learn
