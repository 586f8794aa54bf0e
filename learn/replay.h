#pragma once
// Replay: a ring buffer of transitions (s, a, r, s', terminal), uniform or
// prioritized sampling (Schaul et al.: sum tree, alpha, importance weights
// with beta, priorities from TD errors), and the demonstration buffer.

#include <Eigen/Core>
#include <random>
#include <vector>

#include "learn/mdp.h"

namespace agrl::learn {

/// A sum tree over `capacity` leaves (rounded up to a power of two).
class SumTree {
 public:
  explicit SumTree(int capacity);
  void Set(int i, double priority);
  double Get(int i) const { return tree_[leaves_ + i]; }
  double Total() const { return tree_[1]; }
  /// The leaf where the prefix sum crosses `mass` (0 <= mass < Total()).
  int Find(double mass) const;
  int capacity() const { return capacity_; }

 private:
  int capacity_, leaves_;
  std::vector<double> tree_;
};

struct Batch {
  Eigen::MatrixXf obs, next_obs, actions;  ///< columns are samples
  /// rewards: the (n-step) return R; discount: the factor on Q(s', pi(s')) in
  /// the target, gamma^n, or 0 at a terminal state.
  Eigen::VectorXf rewards, discount, weights;
  std::vector<int> indices;  ///< buffer slots (for priority updates); -1 for demonstrations
  /// Per column: 1 where the cloning term applies (a demonstration's own
  /// automaton state), 0 for a counterfactual one.
  Eigen::VectorXf bc_mask;
  void Resize(int obs_size, int action_size, int n);
};

/// What both replay buffers keep besides their data: a ring's fill level
/// and write head and, when prioritized, a sum tree over the slots'
/// priorities (new slots at the highest priority seen).
class RingSlots {
 public:
  RingSlots(int capacity, bool prioritized, double alpha);
  int size() const { return size_; }
  int capacity() const { return capacity_; }
  bool prioritized() const { return prioritized_; }
  double priority(int i) const { return tree_.Get(i); }
  int head() const { return head_; }
  double max_priority() const { return max_priority_; }
  /// New priorities from |TD error| of the sampled slots.
  void UpdatePriorities(const std::vector<int>& slots, const Eigen::VectorXf& td, int offset,
                        int n);
  /// Checkpoints: puts back the fill level, write head and priorities
  /// (the data columns are restored directly).
  void Restore(int size, int head, const std::vector<double>& leaf_priorities, double max_priority);

 protected:
  /// The slot to write next (given the top priority); moves the head on.
  int Advance();
  /// Sample k of n: a slot (stratified over the total priority, or
  /// uniform) and its importance weight before normalisation.
  int Draw(std::mt19937_64& rng, std::uniform_real_distribution<double>& u, int k, int n,
           double beta, double* w, double* max_w) const;

 private:
  int capacity_, size_ = 0, head_ = 0;
  bool prioritized_;
  double alpha_, max_priority_ = 1.0;
  SumTree tree_;
};

class ReplayBuffer : public RingSlots {
 public:
  ReplayBuffer(int capacity, int obs_size, int action_size, bool prioritized, double alpha = 0.6);
  void Add(const float* obs, const float* action, float reward, const float* next_obs,
           float discount);
  /// Writes n samples into columns [offset, offset + n) of `batch`.
  void Sample(std::mt19937_64& rng, int n, int offset, double beta, Batch* batch) const;
  // The stored data, for checkpoints.
  Eigen::MatrixXf obs, next_obs, actions;
  Eigen::VectorXf rewards, discount;
};

/// Counterfactual experience (after reward machines' CRM, Toro Icarte et
/// al. 2018): one row per env step (s, a, s', the letter and atom
/// robustness of s', the world's termination), sampled with any non-final,
/// non-trap automaton state q and turned into the product's transition
/// ((s, q), a, r, (s', q')) at sampling time: q' = delta(q, L(s')), r =
/// ProductReward(q, q', rho(s')). n-step returns walk the following rows of
/// the episode with the automaton run from q. The rows do not depend on the
/// automaton's size: its states cost nothing per step.
class CounterfactualBuffer : public RingSlots {
 public:
  CounterfactualBuffer(int capacity, const ProductModel& model, int action_size, int n_step,
                       float gamma, bool prioritized, double alpha = 0.6);
  /// One env step: s and s' are env observations (without the one-hot q),
  /// `q` the automaton state it was taken in, `label` what s' read;
  /// `episode_end`: the last step of its episode.
  void Add(const float* obs, const float* action, const float* next_obs, const StepLabel& label,
           int q, bool episode_end);
  /// Writes n samples into columns [offset, offset + n) of `batch`, each a
  /// uniformly drawn (row, q); `own_q`: each row with the state it was
  /// taken in (behaviour cloning). Sets bc_mask (1 where q is the row's own).
  void Sample(std::mt19937_64& rng, int n, int offset, double beta, Batch* batch,
              bool own_q = false) const;
  /// The transition of row `row` taken in state `q` (tests; no allocation
  /// besides the outputs).
  void Transition(int row, int q, float* reward, float* discount, int* next_q,
                  int* bootstrap_row) const;
  /// Bytes stored per row.
  static size_t BytesPerRow(int env_obs_size, int action_size, int num_atoms);
  // The stored data, for checkpoints.
  Eigen::MatrixXf obs, next_obs, actions;
  Eigen::MatrixXd atom_rho;  ///< (atoms + 1) x capacity
  std::vector<uint64_t> letters;
  std::vector<int32_t> own_q;
  std::vector<uint8_t> flags;  ///< bit 0: the world terminated; bit 1: the episode's last row

 private:
  int n_step_;
  float gamma_;
  ProductModel model_;
  struct Pick {
    int row, q;
    double weight;
  };
  mutable std::vector<Pick> picks_;  // Sample's draws (sized once)
};

}  // namespace agrl::learn
