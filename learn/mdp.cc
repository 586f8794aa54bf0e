#include "learn/mdp.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "base/check.h"

namespace agrl::learn {
namespace {

// The automaton run over an env's states.
class Tracker {
 public:
  Tracker(const Env& env, const fsa::Automaton& a)
      : a_(a),
        atoms_(a.atoms(), env.feature_names()),
        features_(env.feature_names().size()),
        rho_(a.atoms().size() + 1) {}

  // Reads the env's current state: updates rho and the letter, returns it.
  uint64_t Read(const Env& env) {
    env.Features(features_.data());
    letter_ = 0;
    atoms_.Evaluate(features_.data(), rho_.data(), &letter_);
    return letter_;
  }
  const std::vector<double>& rho() const { return rho_; }
  const std::vector<double>& features() const { return features_; }
  const fsa::Automaton& automaton() const { return a_; }
  uint64_t letter() const { return letter_; }

 private:
  const fsa::Automaton& a_;
  fsa::AtomEvaluator atoms_;
  std::vector<double> features_, rho_;
  uint64_t letter_ = 0;
};

class ProductMdp final : public Mdp {
 public:
  ProductMdp(Env& env, const fsa::Automaton& a, const ProductOptions& o)
      : env_(env), a_(a), o_(o), tracker_(env, a) {
    for (const auto& s : a.states())
      if (!s.accepting && !s.trap) start_states_.push_back(s.id);
    model_.automaton = &a;
    model_.options = o;
    model_.env_obs_size = env.observation_size();
    model_.active = start_states_;
  }
  const ProductModel* product() const override { return &model_; }
  StepLabel label() const override {
    return {tracker_.letter(), tracker_.rho().data(), world_terminated_};
  }
  int observation_size() const override { return env_.observation_size() + a_.num_states(); }
  int action_size() const override { return env_.action_size(); }
  double action_limit() const override { return env_.action_limit(); }
  const Env& env() const override { return env_; }
  int q() const override { return q_; }
  void HoldQ(int q) override { hold_ = q; }
  double value_max() const override { return ProductValueBound(a_, o_); }

  void Reset(uint64_t seed, bool curriculum) override {
    env_.Reset(seed);
    std::mt19937_64 rng(seed ^ 0xa5a5a5a5ULL);
    int before = a_.initial();
    if (curriculum && !start_states_.empty()) before = start_states_[rng() % start_states_.size()];
    q_ = hold_ >= 0 ? hold_ : a_.Step(before, tracker_.Read(env_));
  }

  Transition Step(const double* action) override {
    EnvStep s = env_.Step(action);
    uint64_t letter = tracker_.Read(env_);
    world_terminated_ = s.terminated;
    Transition t;
    int next = hold_ >= 0 ? hold_ : a_.Step(q_, letter);
    if (hold_ >= 0) {
      t.reward = a_.Reward(q_, tracker_.rho().data(), o_.rho_max);  // a skill: no terminal values
    } else {
      t.reward = ProductReward(a_, o_, q_, next, tracker_.rho().data(), s.terminated);
      q_ = next;
    }
    t.success = hold_ < 0 && q_ == a_.final_state();
    bool failure = hold_ < 0 && q_ == a_.trap_state();
    t.terminal = t.success || failure || s.terminated;
    t.done = t.terminal || s.truncated;
    return t;
  }

  void Observe(double* obs) const override {
    env_.Observe(obs);
    double* onehot = obs + env_.observation_size();
    std::fill(onehot, onehot + a_.num_states(), 0.0);
    onehot[q_] = 1.0;
  }

 private:
  Env& env_;
  const fsa::Automaton& a_;
  ProductOptions o_;
  Tracker tracker_;
  std::vector<int> start_states_;
  ProductModel model_;
  bool world_terminated_ = false;
  int q_ = 0, hold_ = -1;
};

class ShapedMdp final : public Mdp {
 public:
  ShapedMdp(Env& env, const fsa::Automaton& a, const ShapedOptions& o)
      : env_(env), a_(a), tracker_(env, a), progress_(o), observe_(o.observe_progress) {
    for (const auto& r : o.regions) {
      int idx = -1;
      for (size_t i = 0; i < env.feature_names().size(); ++i)
        if (env.feature_names()[i] == "dist_" + r) idx = static_cast<int>(i);
      AGRL_CHECK(idx >= 0, "shaped reward: the env has no dist_<region> feature");
      dist_index_.push_back(idx);
    }
    AGRL_CHECK(o.regions.size() <= 8, "at most 8 regions");
    dist_.resize(o.regions.size());
  }
  int observation_size() const override {
    return env_.observation_size() + (observe_ ? progress_.regions() : 0);
  }
  int action_size() const override { return env_.action_size(); }
  double action_limit() const override { return env_.action_limit(); }
  const Env& env() const override { return env_; }
  int q() const override { return q_; }
  void HoldQ(int) override {}
  double value_max() const override { return progress_.value_max(); }

  void Reset(uint64_t seed, bool) override {
    env_.Reset(seed);
    q_ = a_.Step(a_.initial(), tracker_.Read(env_));
    progress_.Reset(Distances());
  }

  Transition Step(const double* action) override {
    EnvStep s = env_.Step(action);
    q_ = a_.Step(q_, tracker_.Read(env_));
    Transition t;
    t.success = q_ == a_.final_state();
    t.reward = progress_.Step(Distances(), t.success, s.terminated);
    t.terminal = t.success || s.terminated;
    t.done = t.terminal || s.truncated;
    return t;
  }

  void Observe(double* obs) const override {
    env_.Observe(obs);
    if (!observe_) return;
    const int n = env_.observation_size();
    for (int i = 0; i < progress_.regions(); ++i) obs[n + i] = progress_.reached(i) ? 1.0 : 0.0;
  }

 private:
  const double* Distances() {
    for (size_t i = 0; i < dist_.size(); ++i) dist_[i] = tracker_.features()[dist_index_[i]];
    return dist_.data();
  }

  Env& env_;
  const fsa::Automaton& a_;
  Tracker tracker_;
  ShapedProgress progress_;
  bool observe_;
  std::vector<int> dist_index_;
  std::vector<double> dist_;
  int q_ = 0;
};

}  // namespace

StepLabel Mdp::label() const {
  throw std::logic_error("this MDP has no automaton product: no step label");
}

double AbsorbingTail(double value, double gamma) { return value * gamma / (1 - gamma); }

bool ProductTerminal(const fsa::Automaton& a, int next, bool world_terminated) {
  return next == a.final_state() || next == a.trap_state() || world_terminated;
}

double ProductValueBound(const fsa::Automaton& a, const ProductOptions& o) {
  const double step = o.rho_max + std::max(0.0, o.progress_bonus);
  const double tail =
      std::max(0.0, o.success_bonus) + (o.absorbing ? AbsorbingTail(o.rho_max, o.gamma) : 0.0);
  const double loose = o.rho_max / (1 - o.gamma) + std::max(0.0, o.success_bonus) +
                       std::max(0.0, o.progress_bonus) * a.num_states() +
                       (o.absorbing ? AbsorbingTail(o.rho_max, o.gamma) : 0.0);
  // The longest path (in edges) from each state to qf over the non-trap
  // states, by depth-first search; a cycle gives the loose bound.
  const int n = a.num_states();
  std::vector<int> longest(static_cast<size_t>(n), -1), mark(static_cast<size_t>(n), 0);
  bool cycle = false;
  std::function<int(int)> visit = [&](int q) -> int {
    if (q == a.final_state()) return 0;
    if (mark[static_cast<size_t>(q)] == 2) return longest[static_cast<size_t>(q)];
    if (mark[static_cast<size_t>(q)] == 1) {
      cycle = true;
      return 0;
    }
    mark[static_cast<size_t>(q)] = 1;
    int best = 0;
    for (const fsa::AutomatonEdge& e : a.edges())
      if (e.from == q && e.to != q && e.to != a.trap_state())
        best = std::max(best, 1 + visit(e.to));
    mark[static_cast<size_t>(q)] = 2;
    return longest[static_cast<size_t>(q)] = best;
  };
  int path = 0;
  for (const fsa::AutomatonState& s : a.states())
    if (!s.accepting && !s.trap) path = std::max(path, visit(s.id));
  if (cycle) return loose;
  return std::min(loose, path * step + tail);
}

double ProductReward(const fsa::Automaton& a, const ProductOptions& o, int q, int next,
                     const double* atom_rho, bool world_terminated) {
  double r = a.Reward(q, atom_rho, o.rho_max);
  const bool success = next == a.final_state(),
             failure = next == a.trap_state() || (world_terminated && !success);
  if (next != q && next != a.trap_state()) r += o.progress_bonus;
  if (success) r += o.success_bonus + (o.absorbing ? AbsorbingTail(o.rho_max, o.gamma) : 0.0);
  if (failure) r += -o.failure_penalty + (o.absorbing ? AbsorbingTail(-o.rho_max, o.gamma) : 0.0);
  return r;
}

double ShapedReward(unsigned b, const double* dist, int regions, bool ordered, double eps) {
  const unsigned n = static_cast<unsigned>(regions), all = (1u << n) - 1;
  if (b == all) return -2;  // "otherwise": nothing left to reward
  if (ordered) {
    // r_phi1: the next region in order, if b is a prefix (000, 100, 110).
    for (unsigned i = 0; i < n; ++i)
      if (b == (1u << i) - 1) return eps - dist[i];
    return -2;
  }
  // r_phi2: the best of the regions not yet reached.
  double best = -1e300;
  for (unsigned i = 0; i < n; ++i)
    if (!(b >> i & 1)) best = std::max(best, eps - dist[i]);
  return best;
}

double ShapedReward(unsigned b, const std::vector<double>& dist, bool ordered, double eps) {
  return ShapedReward(b, dist.data(), static_cast<int>(dist.size()), ordered, eps);
}

int ShapedProgress::Update(const double* dist) {
  int added = 0;
  for (int i = 0; i < regions(); ++i)
    if (dist[i] < o_.epsilon && !reached(i)) {
      // Ordered: a region counts once the ones before it are done (b = 100, 110, ...).
      if (!o_.ordered || b_ == (1u << i) - 1) {
        b_ |= 1u << i;
        ++added;
      }
    }
  return added;
}

double ShapedProgress::Step(const double* dist, bool success, bool terminated) {
  double r = ShapedReward(b_, dist, regions(), o_.ordered, o_.epsilon);
  r += o_.progress_bonus * Update(dist);
  if (success) r += o_.success_bonus;
  // Ending the episode by hitting the table must not beat continuing: the
  // same penalty as the product MDP's failure.
  if (terminated && !success) r -= o_.termination_penalty;
  return r;
}

double ShapedProgress::value_max() const {
  // The shaped reward is at most epsilon per step (epsilon - |p| or -2);
  // each region's bonus comes once, the success bonus at the end.
  return std::max(o_.epsilon, 0.0) / (1 - o_.gamma) + std::max(0.0, o_.success_bonus) +
         std::max(0.0, o_.progress_bonus) * regions();
}

ProductRun::ProductRun(const fsa::Automaton& a, const std::vector<std::string>& feature_names,
                       const ProductOptions& o)
    : atoms_(a.atoms(), feature_names), rho_(a.atoms().size() + 1) {
  model_.automaton = &a;
  model_.options = o;
  for (const auto& s : a.states())
    if (!s.accepting && !s.trap) model_.active.push_back(s.id);
}

int ProductRun::Reset(const double* features) {
  atoms_.Evaluate(features, rho_.data(), &letter_);
  world_terminated_ = false;
  q_ = model_.automaton->Step(model_.automaton->initial(), letter_);
  return q_;
}

Transition ProductRun::Step(const double* features, bool world_terminated) {
  atoms_.Evaluate(features, rho_.data(), &letter_);
  world_terminated_ = world_terminated;
  const ProductOutcome o = ProductTransition(*model_.automaton, model_.options, q_, letter_,
                                             rho_.data(), world_terminated);
  q_ = o.next;
  Transition t;
  t.reward = o.reward;
  t.success = q_ == model_.automaton->final_state();
  t.terminal = t.done = o.terminal;
  return t;
}

void ProductRun::Counterfactual(int* next, double* reward, uint8_t* terminal) const {
  for (size_t k = 0; k < model_.active.size(); ++k) {
    const ProductOutcome o = ProductTransition(*model_.automaton, model_.options, model_.active[k],
                                               letter_, rho_.data(), world_terminated_);
    next[k] = o.next;
    reward[k] = o.reward;
    terminal[k] = o.terminal ? 1 : 0;
  }
}

std::unique_ptr<Mdp> MakeProductMdp(Env& env, const fsa::Automaton& a, const ProductOptions& o) {
  return std::make_unique<ProductMdp>(env, a, o);
}

std::unique_ptr<Mdp> MakeShapedMdp(Env& env, const fsa::Automaton& a, const ShapedOptions& o) {
  return std::make_unique<ShapedMdp>(env, a, o);
}

}  // namespace agrl::learn
