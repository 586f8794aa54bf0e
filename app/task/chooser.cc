#include "app/task/chooser.h"

#include <algorithm>
#include <functional>
#include <limits>

namespace agrl::task {

int RegionOfAtom(fsa::Formula atom, const sim::SceneSpec& scene) {
  // A predicate named after a region is about it; otherwise the region
  // whose features (dist_<name>, <name>_x|y|z) the definition uses, when
  // there is exactly one.
  if (atom.kind() == fsa::Kind::kPredicate) {
    int r = scene.FindRegion(atom.name());
    if (r >= 0) return r;
  }
  std::vector<std::string> used;
  fsa::Formula def = atom.kind() == fsa::Kind::kPredicate ? atom.definition() : atom;
  std::function<void(fsa::Formula)> walk = [&](fsa::Formula f) {
    if (f.is_null()) return;
    if (f.kind() == fsa::Kind::kCompare) {
      f.lhs().CollectFeatures(&used);
      f.rhs().CollectFeatures(&used);
    }
    for (fsa::Formula c : f.children()) walk(c);
  };
  walk(def);
  int region = -1;
  for (const auto& u : used) {
    for (size_t i = 0; i < scene.regions.size(); ++i) {
      const std::string& n = scene.regions[i].name;
      if (u == "dist_" + n || u == n + "_x" || u == n + "_y" || u == n + "_z") {
        if (region >= 0 && region != static_cast<int>(i)) return -1;  // about two regions
        region = static_cast<int>(i);
      }
    }
  }
  return region;
}

AutomatonChooser::AutomatonChooser(const fsa::Automaton& a, const sim::SceneSpec& scene,
                                   const std::vector<std::string>& features, DiskOrder order)
    : automaton_(a),
      scene_(scene),
      atoms_(a.atoms(), features),
      rho_(a.atoms().size() + 1),
      features_(features.size()),
      hypothetical_(features.size()),
      order_(order) {
  for (fsa::Formula atom : a.atoms()) atom_region_.push_back(RegionOfAtom(atom, scene));
  auto index = [&](const std::string& name) {
    auto it = std::find(features.begin(), features.end(), name);
    return it == features.end() ? -1 : static_cast<int>(it - features.begin());
  };
  for (const auto& r : scene.regions) {
    dist_index_.push_back(index("dist_" + r.name));
    rel_index_.push_back(index(r.name + "_x"));
  }
}

void AutomatonChooser::Reset(const double* features) {
  q_ = automaton_.initial();
  target_ = -1;
  Observe(features);
}

void AutomatonChooser::Observe(const double* features) {
  std::copy(features, features + features_.size(), features_.begin());
  uint64_t letter = 0;
  atoms_.Evaluate(features, rho_.data(), &letter);
  int q = automaton_.Step(q_, letter);
  if (q != q_) target_ = -1;  // progress: choose again
  q_ = q;
}

std::vector<int> AutomatonChooser::Candidates(int q) const {
  // Products of D_q with one positive literal about a region: go there.
  std::vector<int> candidates;
  for (const fsa::Cube& c : automaton_.states()[q].reward_guard) {
    int disk = -1, positives = 0;
    for (size_t i = 0; i < atom_region_.size(); ++i)
      if ((c.care >> i & 1) && (c.value >> i & 1)) ++positives, disk = atom_region_[i];
    if (positives == 1 && disk >= 0 &&
        std::find(candidates.begin(), candidates.end(), disk) == candidates.end())
      candidates.push_back(disk);
  }
  std::sort(candidates.begin(), candidates.end());
  return candidates;
}

double AutomatonChooser::Tour(int q, const Eigen::Vector3d& at, int depth, int* first) {
  *first = -1;
  if (q == automaton_.final_state()) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  const int nr = static_cast<int>(scene_.regions.size());
  if (depth > 2 * nr || q == automaton_.trap_state()) return best;
  for (int c : Candidates(q)) {
    if (dist_index_[c] < 0 || rel_index_[c] < 0)
      continue;  // the features do not say where the disk is
    // The features with the gripper at disk c: its distances and offsets to
    // every disk; the other features as they are now.
    Eigen::Vector3d pc(&features_[static_cast<size_t>(rel_index_[c])]);
    hypothetical_ = features_;
    for (int d = 0; d < nr; ++d) {
      if (dist_index_[d] < 0 || rel_index_[d] < 0) continue;
      Eigen::Vector3d rel = Eigen::Vector3d(&features_[static_cast<size_t>(rel_index_[d])]) - pc;
      hypothetical_[static_cast<size_t>(dist_index_[d])] =
          sim::RegionDistance(scene_.regions[d], rel);
      for (int k = 0; k < 3; ++k) hypothetical_[static_cast<size_t>(rel_index_[d] + k)] = rel[k];
    }
    uint64_t letter = 0;
    atoms_.Evaluate(hypothetical_.data(), rho_.data(), &letter);
    int next = automaton_.Step(q, letter);
    if (next == q) continue;  // visiting c makes no progress
    int ignored;
    double cost = (pc - at).norm() + Tour(next, pc, depth + 1, &ignored);
    if (cost < best) best = cost, *first = c;
  }
  return best;
}

int AutomatonChooser::Choose(std::mt19937_64& rng) {
  if (q_ == automaton_.final_state() || q_ == automaton_.trap_state()) return -1;
  if (target_ >= 0) return target_;
  std::vector<int> candidates = Candidates(q_);
  if (candidates.empty()) return -1;  // nothing this demonstrator knows how to do
  switch (order_) {
    case DiskOrder::kRandom:
      target_ = candidates[rng() % candidates.size()];
      break;
    case DiskOrder::kFixed:
      target_ = candidates.front();
      break;
    case DiskOrder::kShortest: {
      int first = -1;
      Tour(q_, Eigen::Vector3d::Zero(), 0, &first);
      target_ = first >= 0 ? first : candidates.front();
      break;
    }
  }
  return target_;
}

void AutomatonChooser::Avoid(std::vector<int>* regions) const {
  regions->clear();
  if (target_ < 0) return;
  for (size_t i = 0; i < scene_.regions.size(); ++i)
    if (scene_.regions[i].role == sim::RegionRole::kObstacle && static_cast<int>(i) != target_)
      regions->push_back(static_cast<int>(i));
  // The negative literals of the products of D_q that lead to the target.
  for (const fsa::Cube& c : automaton_.states()[q_].reward_guard) {
    int positive = -1, positives = 0;
    for (size_t i = 0; i < atom_region_.size(); ++i)
      if ((c.care >> i & 1) && (c.value >> i & 1)) ++positives, positive = atom_region_[i];
    if (positives != 1 || positive != target_) continue;
    for (size_t i = 0; i < atom_region_.size(); ++i)
      if ((c.care >> i & 1) && !(c.value >> i & 1) && atom_region_[i] >= 0 &&
          atom_region_[i] != target_ &&
          std::find(regions->begin(), regions->end(), atom_region_[i]) == regions->end())
        regions->push_back(atom_region_[i]);
  }
}

// The most automaton transitions a run from q0 to qf can take without
// revisiting a state (self-loops aside): how many visits the task asks for
// at most. Bounded search; the number of states when it runs out.
int ProgressSteps(const fsa::Automaton& a) {
  const int n = a.num_states(), qf = a.final_state();
  if (qf < 0) return 0;
  std::vector<std::vector<int>> next(static_cast<size_t>(n));
  for (const auto& e : a.edges())
    if (e.from != e.to && e.to != a.trap_state()) next[static_cast<size_t>(e.from)].push_back(e.to);
  std::vector<char> on(static_cast<size_t>(n), 0);
  long budget = 1 << 16;
  int best = 0;
  std::function<void(int, int)> dfs = [&](int q, int depth) {
    if (--budget < 0) return;
    if (q == qf) {
      best = std::max(best, depth);
      return;
    }
    on[static_cast<size_t>(q)] = 1;
    for (int t : next[static_cast<size_t>(q)])
      if (!on[static_cast<size_t>(t)]) dfs(t, depth + 1);
    on[static_cast<size_t>(q)] = 0;
  };
  dfs(a.initial(), 0);
  return budget < 0 ? n : best;
}

}  // namespace agrl::task
