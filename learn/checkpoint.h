#pragma once
// Checkpoints in HDF5 (readable from h5py): the networks, their targets,
// Adam's moments, step counters, the formula and the sizes. Written to a
// temporary file and renamed. A corrupted or mismatched file is a
// CheckpointError naming the file and what is wrong.

#include <stdexcept>
#include <string>

#include "learn/ddpg.h"

namespace agrl::learn {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CheckpointMeta {
  std::string formula, env, reward;  ///< reward: "fsa" or "shaped"
  int obs_size = 0, action_size = 0;
  long long env_steps = 0, episodes = 0;
  double action_limit = 1;
};

void SaveCheckpoint(const std::string& path, const Agent& agent, const CheckpointMeta& meta);
/// Reads the meta data only.
CheckpointMeta ReadCheckpointMeta(const std::string& path);
/// Restores `agent` (its sizes must match the file).
void LoadCheckpoint(const std::string& path, Agent* agent, CheckpointMeta* meta);

}  // namespace agrl::learn
