#pragma once
// The training loop of the paper (Algorithm 1 with DDPG + PER + a
// demonstration buffer): behaviour cloning first, then cycles of
// exploration episodes and updates, evaluations every N env steps appended
// to progress.csv.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fsa/automaton.h"
#include "fsa/robustness.h"
#include "learn/checkpoint.h"
#include "learn/ddpg.h"
#include "learn/mdp.h"
#include "learn/replay.h"

namespace agrl::learn {

struct TrainConfig {
  std::string preset = "fast";
  long long total_steps = 200000;  ///< env steps
  int episodes_per_cycle = 5;      ///< exploration episodes before each round of updates
  int updates_per_cycle = 10;      ///< the paper: 5 episodes, then 10 updates
  double updates_per_step = 0;     ///< when > 0: this many updates per env step collected instead
  int batch_interaction = 32, batch_demo = 32;
  double exploration_noise = 0.2;  ///< stationary std, in units of the action limit
  /// The noise process per action dimension: x <- (1 - theta) x + noise *
  /// sqrt(1 - (1 - theta)^2) N(0, 1), i.e. Ornstein-Uhlenbeck in discrete
  /// time with a correlation time of about 1 / theta steps and stationary
  /// std `exploration_noise`; 1: independent Gaussian per step.
  double noise_theta = 1.0;
  /// Without demonstrations: the std of the same process, alone, for the
  /// first warmup_steps env steps, before the first update.
  double warmup_noise = 1.0;
  bool curriculum = true;        ///< random initial automaton state (the paper)
  long long eval_every = 25000;  ///< env steps; the paper: 25,000
  int eval_episodes = 10;
  int bc_updates = 2000;  ///< behaviour-cloning steps before RL (0: none)
  int replay_capacity = 1000000;
  bool prioritized = true;
  double per_alpha = 0.6, per_beta_start = 0.4;
  /// Without demonstrations: env steps of random actions (warmup_noise)
  /// collected before the first update.
  long long warmup_steps = 1000;
  /// Counterfactual experience: every env step is replayed in every
  /// non-final, non-trap automaton state (product MDPs only).
  bool crm = false;
  /// Hindsight relabelling of region positions, with counterfactual
  /// experience and an Env that supports it (Env::relabeller()): the
  /// relabelled copies stored per episode, each with its target regions
  /// moved to where the gripper went (sim/relabel.h), every state's
  /// observation, features, letter and atom robustness recomputed; a
  /// fractional part is the odds of one more copy. 0: none.
  double relabel = 0;
  /// Running normalisation of the env's observation (ObsNorm).
  bool normalize_obs = false;
  /// n-step returns (1: the paper's one-step TD): R = sum_{k<n} gamma^k r,
  /// bootstrapped with gamma^n, for interaction and demonstration data.
  int n_step = 1;
  /// The learning rates at the end of the run, as a fraction of their
  /// start, reached linearly over schedule_steps (1: constant, the paper).
  double lr_end = 1.0;
  /// The env steps the schedules (lr_end, the prioritized replay's beta)
  /// span; 0: total_steps. A run that ends before its budget (agrl train
  /// --end-after) keeps its whole budget's schedules, so it is the first
  /// part of the full run, not a compressed one.
  long long schedule_steps = 0;
  uint64_t seed = 0;
  AgentConfig agent;
};

/// The paper's preset (5 episodes, 10 updates, lr 3e-4, gamma 0.99, 32 + 32)
/// and the default "fast" one.
TrainConfig Preset(const std::string& name);

/// The n-step targets of one episode of `length` rewards: for each t,
/// returns[t] = sum_{k<m} gamma^k r_{t+k} with m = min(n, length - t),
/// spans[t] = m (the bootstrap state is s_{t+m}) and discounts[t] = gamma^m,
/// or 0 when the episode ended in a terminal state inside the window.
void NStepReturns(const float* rewards, int length, bool terminal, int n, float gamma,
                  float* returns, float* discounts, int* spans);

/// One demonstration transition in the MDP's observation space.
struct DemoTransition {
  std::vector<float> obs, action, next_obs;  ///< action normalised to [-1, 1]
  float reward = 0;
  bool terminal = false;
  // What counterfactual experience needs: the letter and atom robustness
  // of the next state, and the automaton state the step was taken in.
  uint64_t letter = 0;
  std::vector<double> atom_rho;
  int q = 0;
};

/// The paper's Q-appended demonstration (Algorithm 1, step 2): runs the
/// automaton over the demonstration's features (rows s_0..s_N; q_{-1} = q0)
/// and returns its transitions in the product's terms: (s_t ++ onehot(q_t),
/// a_t / action_limit clipped to [-1, 1], the product's reward, s_{t+1} ++
/// onehot(q_{t+1}), terminal at qf or the trap), up to the first terminal.
std::vector<DemoTransition> QAppendedDemo(const fsa::Automaton& automaton,
                                          const ProductOptions& options,
                                          const std::vector<std::string>& feature_names,
                                          const Eigen::MatrixXd& observations,
                                          const Eigen::MatrixXd& actions,
                                          const Eigen::MatrixXd& features, double action_limit);

/// One evaluation episode: how it ended.
struct EpisodeOutcome {
  int steps = 0;
  bool success = false;
  /// Ended before the horizon without success: the world's termination
  /// (the arm's gripper at the table) or the automaton's trap.
  bool terminated = false;
  int q = 0;  ///< the automaton state at the end
  double robustness = 0;
};

struct EvalResult {
  int episodes = 0;
  int horizon = 0;  ///< the env's: what a failed episode counts as in steps_all_mean
  std::vector<EpisodeOutcome> outcomes;  ///< one per episode
  double success_rate = 0;
  double steps_to_finish_mean = 0;  ///< over successful episodes (horizon when none)
  double steps_all_mean =
      0;  ///< over all episodes, a failure counting as the horizon (the paper's Table 1)
  double robustness_mean = 0, robustness_std = 0;
};

/// Runs `episodes` deterministic episodes from q0 (or with q held) and
/// scores them: success (qf reached), steps, robustness of the trajectory.
EvalResult Evaluate(Mdp& mdp, const Agent& agent, fsa::Formula phi, int episodes, uint64_t seed,
                    int hold_q = -1,
                    const std::function<void(int episode, int step, const Mdp&)>& on_step = {});

struct ProgressRow {
  long long env_steps = 0, updates = 0, episodes = 0;
  double seconds = 0;
  EvalResult eval;
  Losses losses;
};

class Trainer {
 public:
  Trainer(Mdp& mdp, fsa::Formula phi, const TrainConfig& config, std::vector<DemoTransition> demos);
  /// Runs to total_steps (or until `stop()` says so); calls `on_eval`
  /// after every evaluation. Returns the last evaluation.
  EvalResult Run(const std::function<void(const ProgressRow&)>& on_eval,
                 const std::function<bool()>& stop = {});
  Agent& agent() { return agent_; }
  const Agent& agent() const { return agent_; }
  /// The configuration it trains with.
  const TrainConfig& config() const { return c_; }
  long long env_steps() const { return env_steps_; }
  long long episodes() const { return episodes_; }
  /// Everything the run needs to continue (with the replay buffer unless
  /// `with_replay` is false; then it cannot continue bit for bit).
  TrainerSnapshot Snapshot(bool with_replay = true) const;
  /// Continues from a snapshot of a trainer built with the same MDP, config
  /// and demonstrations: the next Run() goes on as if it had not stopped.
  void Restore(const TrainerSnapshot& s);

 private:
  void Explore(int episodes);
  // One episode's transitions, kept until it ends for the n-step returns.
  struct Episode {
    Eigen::MatrixXf obs, actions;  ///< columns: s_0..s_len and a_0..a_{len-1}
    std::vector<float> rewards;
    int length = 0;
    bool terminal = false;
  };
  void AddEpisode(const Episode& e, ReplayBuffer* buffer);

  std::vector<float> returns_, discounts_;  // AddEpisode's scratch (no allocation once sized)
  std::vector<int> spans_;
  void UpdateRound(long long steps_collected);

  Mdp& mdp_;
  fsa::Formula phi_;
  TrainConfig c_;
  Agent agent_;
  const ProductModel* crm_model_;  // null: plain replay
  bool has_demos_;
  ReplayBuffer replay_, demos_;
  std::unique_ptr<CounterfactualBuffer> crm_replay_, crm_demos_;
  std::vector<float> noise_state_, prev_obs_;
  std::mt19937_64 rng_;
  Batch batch_, demo_batch_;
  Eigen::VectorXf td_;
  long long env_steps_ = 0, episodes_ = 0, next_eval_ = 0, last_eval_ = -1;
  bool started_ = false;
  Losses last_;
  std::vector<float> obs_, act_;
  std::vector<double> act_env_, obs_d_;
  Episode episode_;

  // Hindsight relabelling (TrainConfig::relabel): the episode's recorded
  // states and actions, and the scratch that turns them into rows under
  // other region centres (sized once: nothing is allocated per episode).
  void RecordForRelabelling(int t);
  void AddRelabelled(int length, bool world_terminated);
  const RegionRelabeller* relabeller_ = nullptr;
  std::unique_ptr<fsa::AtomEvaluator> relabel_atoms_;
  std::vector<double> relabel_states_, relabel_centres_, relabel_moved_, relabel_obs_,
      relabel_features_, relabel_rho_;
  std::vector<float> relabel_prev_, relabel_next_;
  Eigen::MatrixXf relabel_actions_;
  int relabel_q0_ = 0;
  long long relabelled_ = 0;

 public:
  /// Episodes stored a second time, relabelled (TrainConfig::relabel).
  long long relabelled_episodes() const { return relabelled_; }
};

}  // namespace agrl::learn
