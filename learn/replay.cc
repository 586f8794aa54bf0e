#include "learn/replay.h"

#include <algorithm>
#include <cmath>

#include "base/check.h"

namespace agrl::learn {

SumTree::SumTree(int capacity) : capacity_(capacity), leaves_(1) {
  while (leaves_ < capacity) leaves_ *= 2;
  tree_.assign(2 * leaves_, 0.0);
}

void SumTree::Set(int i, double p) {
  int k = leaves_ + i;
  tree_[k] = p;
  for (k /= 2; k >= 1; k /= 2) tree_[k] = tree_[2 * k] + tree_[2 * k + 1];
}

int SumTree::Find(double mass) const {
  int k = 1;
  while (k < leaves_) {
    if (mass < tree_[2 * k] || tree_[2 * k + 1] <= 0) {
      k = 2 * k;
    } else {
      mass -= tree_[2 * k];
      k = 2 * k + 1;
    }
  }
  return std::min(k - leaves_, capacity_ - 1);
}

RingSlots::RingSlots(int capacity, bool prioritized, double alpha)
    : capacity_(capacity),
      prioritized_(prioritized),
      alpha_(alpha),
      tree_(prioritized ? capacity : 1) {}

int RingSlots::Advance() {
  const int i = head_;
  if (prioritized_) tree_.Set(i, std::pow(max_priority_, alpha_));  // new samples: the top priority
  head_ = (head_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
  return i;
}

int RingSlots::Draw(std::mt19937_64& rng, std::uniform_real_distribution<double>& u, int k, int n,
                    double beta, double* w, double* max_w) const {
  AGRL_CHECK(size_ > 0, "sampling an empty buffer");
  if (!prioritized_) {
    *w = 1.0;
    return static_cast<int>(rng() % static_cast<uint64_t>(size_));
  }
  // Stratified: one draw per equal slice of the total priority.
  const double total = tree_.Total();
  const double mass = (k + u(rng)) * total / n;
  const int i = tree_.Find(std::min(mass, total * (1 - 1e-12)));
  const double p = tree_.Get(i) / total;
  *w = std::pow(size_ * p, -beta);
  *max_w = std::max(*max_w, *w);
  return i;
}

void RingSlots::UpdatePriorities(const std::vector<int>& slots, const Eigen::VectorXf& td,
                                 int offset, int n) {
  if (!prioritized_) return;
  for (int k = 0; k < n; ++k) {
    double p = std::fabs(td[offset + k]) + 1e-3;
    max_priority_ = std::max(max_priority_, p);
    tree_.Set(slots[offset + k], std::pow(p, alpha_));
  }
}

void RingSlots::Restore(int size, int head, const std::vector<double>& leaf, double max_priority) {
  AGRL_CHECK(size >= 0 && size <= capacity_ && head >= 0 && head < capacity_,
             "replay restore: bad fill level");
  size_ = size;
  head_ = head;
  max_priority_ = max_priority;
  if (prioritized_)
    for (int i = 0; i < size; ++i) tree_.Set(i, leaf[static_cast<size_t>(i)]);
}

void Batch::Resize(int o, int a, int n) {
  obs.resize(o, n);
  next_obs.resize(o, n);
  actions.resize(a, n);
  rewards.resize(n);
  discount.resize(n);
  weights.resize(n);
  indices.resize(n);
  bc_mask.setOnes(n);
}

ReplayBuffer::ReplayBuffer(int capacity, int o, int a, bool prioritized, double alpha)
    : RingSlots(capacity, prioritized, alpha),
      obs(o, capacity),
      next_obs(o, capacity),
      actions(a, capacity),
      rewards(capacity),
      discount(capacity) {}

void ReplayBuffer::Add(const float* o, const float* a, float r, const float* o2, float d) {
  const int i = Advance();
  obs.col(i) = Eigen::Map<const Eigen::VectorXf>(o, obs.rows());
  next_obs.col(i) = Eigen::Map<const Eigen::VectorXf>(o2, obs.rows());
  actions.col(i) = Eigen::Map<const Eigen::VectorXf>(a, actions.rows());
  rewards[i] = r;
  discount[i] = d;
}

void ReplayBuffer::Sample(std::mt19937_64& rng, int n, int offset, double beta, Batch* b) const {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double max_w = 0;
  for (int k = 0; k < n; ++k) {
    double w;
    const int i = Draw(rng, u, k, n, beta, &w, &max_w);
    int c = offset + k;
    b->obs.col(c) = obs.col(i);
    b->next_obs.col(c) = next_obs.col(i);
    b->actions.col(c) = actions.col(i);
    b->rewards[c] = rewards[i];
    b->discount[c] = discount[i];
    b->weights[c] = static_cast<float>(w);
    b->indices[c] = i;
  }
  if (prioritized() && max_w > 0)
    for (int k = 0; k < n; ++k) b->weights[offset + k] /= static_cast<float>(max_w);
}

CounterfactualBuffer::CounterfactualBuffer(int capacity, const ProductModel& m, int a, int n_step,
                                           float gamma, bool prioritized, double alpha)
    : RingSlots(capacity, prioritized, alpha),
      obs(m.env_obs_size, capacity),
      next_obs(m.env_obs_size, capacity),
      actions(a, capacity),
      atom_rho(static_cast<int>(m.automaton->atoms().size()) + 1, capacity),
      letters(static_cast<size_t>(capacity)),
      own_q(static_cast<size_t>(capacity)),
      flags(static_cast<size_t>(capacity)),
      n_step_(std::max(1, n_step)),
      gamma_(gamma),
      model_(m) {
  AGRL_CHECK(!m.active.empty(), "counterfactual experience: the automaton has no active state");
}

size_t CounterfactualBuffer::BytesPerRow(int o, int a, int atoms) {
  return sizeof(float) * static_cast<size_t>(2 * o + a) +
         sizeof(double) * static_cast<size_t>(atoms + 1) + sizeof(uint64_t) + sizeof(int32_t) +
         sizeof(uint8_t);
}

void CounterfactualBuffer::Add(const float* o, const float* a, const float* o2, const StepLabel& l,
                               int q, bool episode_end) {
  const int i = Advance();
  obs.col(i) = Eigen::Map<const Eigen::VectorXf>(o, obs.rows());
  next_obs.col(i) = Eigen::Map<const Eigen::VectorXf>(o2, obs.rows());
  actions.col(i) = Eigen::Map<const Eigen::VectorXf>(a, actions.rows());
  atom_rho.col(i) = Eigen::Map<const Eigen::VectorXd>(l.atom_rho, atom_rho.rows());
  letters[static_cast<size_t>(i)] = l.letter;
  own_q[static_cast<size_t>(i)] = q;
  flags[static_cast<size_t>(i)] =
      static_cast<uint8_t>((l.world_terminated ? 1 : 0) | (episode_end ? 2 : 0));
}

void CounterfactualBuffer::Transition(int row, int q, float* reward, float* discount, int* next_q,
                                      int* bootstrap_row) const {
  const fsa::Automaton& a = *model_.automaton;
  double ret = 0, g = 1;
  int j = row, cur = q;
  for (int k = 0; k < n_step_; ++k) {
    const size_t jj = static_cast<size_t>(j);
    const bool world = (flags[jj] & 1) != 0;
    const ProductOutcome o =
        ProductTransition(a, model_.options, cur, letters[jj], atom_rho.col(j).data(), world);
    ret += g * o.reward;
    g *= gamma_;
    cur = o.next;
    if (o.terminal) {
      g = 0;
      break;
    }
    if ((flags[jj] & 2) != 0 || k + 1 == n_step_) break;
    j = (j + 1) % capacity();
  }
  *reward = static_cast<float>(ret);
  *discount = static_cast<float>(g);
  *next_q = cur;
  *bootstrap_row = j;
}

void CounterfactualBuffer::Sample(std::mt19937_64& rng, int n, int offset, double beta, Batch* b,
                                  bool own) const {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int no = static_cast<int>(obs.rows()), nq = model_.automaton->num_states();
  const uint64_t na = model_.active.size();
  // First every draw, prefetching the rows the transitions read: the
  // samples' memory latencies then overlap instead of adding up.
  if (picks_.size() < static_cast<size_t>(n)) picks_.resize(static_cast<size_t>(n));
  double max_w = 0;
  for (int k = 0; k < n; ++k) {
    double w;
    const int i = Draw(rng, u, k, n, beta, &w, &max_w);
    const int q = own ? own_q[static_cast<size_t>(i)] : model_.active[rng() % na];
    picks_[static_cast<size_t>(k)] = {i, q, w};
    __builtin_prefetch(obs.col(i).data());
    __builtin_prefetch(next_obs.col(i).data());
    __builtin_prefetch(actions.col(i).data());
    __builtin_prefetch(atom_rho.col(i).data());
    __builtin_prefetch(&letters[static_cast<size_t>(i)]);
    __builtin_prefetch(&flags[static_cast<size_t>(i)]);
  }
  for (int k = 0; k < n; ++k) {
    const auto [i, q, w] = picks_[static_cast<size_t>(k)];
    float r = 0, d = 0;
    int next = 0, j = 0;
    Transition(i, q, &r, &d, &next, &j);
    const int c = offset + k;
    b->obs.col(c).head(no) = obs.col(i);
    b->obs.col(c).tail(nq).setZero();
    b->obs(no + q, c) = 1.0f;
    b->next_obs.col(c).head(no) = next_obs.col(j);
    b->next_obs.col(c).tail(nq).setZero();
    b->next_obs(no + next, c) = 1.0f;
    b->actions.col(c) = actions.col(i);
    b->rewards[c] = r;
    b->discount[c] = d;
    b->weights[c] = static_cast<float>(w);
    b->indices[c] = i;
    b->bc_mask[c] = q == own_q[static_cast<size_t>(i)] ? 1.0f : 0.0f;
  }
  if (prioritized() && max_w > 0)
    for (int k = 0; k < n; ++k) b->weights[offset + k] /= static_cast<float>(max_w);
}

}  // namespace agrl::learn
