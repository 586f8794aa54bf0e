#pragma once
// Replay: a ring buffer of transitions (s, a, r, s', terminal), uniform or
// prioritized sampling (Schaul et al.: sum tree, alpha, importance weights
// with beta, priorities from TD errors), and the demonstration buffer.

#include <Eigen/Core>
#include <random>
#include <vector>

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
  void Resize(int obs_size, int action_size, int n);
};

class ReplayBuffer {
 public:
  ReplayBuffer(int capacity, int obs_size, int action_size, bool prioritized, double alpha = 0.6);
  void Add(const float* obs, const float* action, float reward, const float* next_obs, float discount);
  int size() const { return size_; }
  int capacity() const { return capacity_; }
  /// Writes n samples into columns [offset, offset + n) of `batch`.
  void Sample(std::mt19937_64& rng, int n, int offset, double beta, Batch* batch) const;
  /// New priorities from |TD error| of the sampled slots.
  void UpdatePriorities(const std::vector<int>& slots, const Eigen::VectorXf& td, int offset, int n);
  bool prioritized() const { return prioritized_; }
  double priority(int i) const { return tree_.Get(i); }
  // The stored data, for checkpoints.
  Eigen::MatrixXf obs, next_obs, actions;
  Eigen::VectorXf rewards, discount;
  int head() const { return head_; }
  double max_priority() const { return max_priority_; }
  /// Checkpoints: puts back the fill level, write head and priorities
  /// (the data columns are restored directly).
  void Restore(int size, int head, const std::vector<double>& leaf_priorities, double max_priority);

 private:
  int capacity_, size_ = 0, head_ = 0;
  bool prioritized_;
  double alpha_, max_priority_ = 1.0;
  SumTree tree_;
};

}  // namespace agrl::learn
