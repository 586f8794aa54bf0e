#pragma once
// Checkpoints in HDF5 (readable from h5py): the networks, their targets,
// Adam's moments, step counters, the formula and the sizes. Written to a
// temporary file and renamed. A corrupted or mismatched file is a
// CheckpointError naming the file and what is wrong.

#include <stdexcept>
#include <string>

#include "base/error.h"
#include "learn/ddpg.h"

namespace agrl::learn {

class CheckpointError : public base::Error {
 public:
  using base::Error::Error;
};

struct CheckpointMeta {
  std::string formula, env, reward;  ///< reward: "fsa", "shaped" or "shaped-plus"
  std::string config;                ///< the run's resolved configuration (YAML text)
  std::string scene;  ///< the world's resolved scene (YAML, with the robot file's hash)
  int obs_size = 0, action_size = 0;
  long long env_steps = 0, episodes = 0;
  double action_limit = 1;
};

/// What a training run needs besides the agent to continue bit for bit.
struct TrainerSnapshot {
  std::string rng;  ///< the trainer's generator (std::mt19937_64 text form)
  long long env_steps = 0, episodes = 0, next_eval = 0, last_eval = -1;
  bool started = false;  ///< behaviour cloning and the first evaluation are done
  Losses last;
  int replay_size = 0, replay_head = 0;
  double max_priority = 1;
  Eigen::MatrixXf obs, next_obs, actions;  ///< the filled replay slots (columns)
  Eigen::VectorXf rewards, discount;
  std::vector<double> priorities;  ///< leaf priorities (empty: uniform replay)
  /// Counterfactual replay (crm): obs and next_obs hold env observations,
  /// rewards and discount are empty, and these hold the rest of each row.
  bool crm = false;
  Eigen::MatrixXd atom_rho;
  std::vector<uint64_t> letters;
  std::vector<int32_t> own_q;
  std::vector<uint8_t> flags;
};

/// Writes the agent (networks, targets, Adam state, its noise generator) and,
/// when `trainer` is given, the trainer's state and replay buffer.
void SaveCheckpoint(const std::string& path, const Agent& agent, const CheckpointMeta& meta,
                    const TrainerSnapshot* trainer = nullptr);
/// Reads the meta data only.
CheckpointMeta ReadCheckpointMeta(const std::string& path);
/// Restores `agent` (its sizes must match the file). `policy_only`: the
/// actor alone (for evaluation; the critics' shapes then do not matter).
void LoadCheckpoint(const std::string& path, Agent* agent, CheckpointMeta* meta,
                    bool policy_only = false);
/// Restores the trainer's state; CheckpointError when the file has none.
void LoadTrainerSnapshot(const std::string& path, TrainerSnapshot* trainer);

}  // namespace agrl::learn
