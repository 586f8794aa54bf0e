#pragma once
// The automaton-guided region chooser the demonstrator follows: in state q
// it heads for a region D_q allows.

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "fsa/automaton.h"
#include "fsa/robustness.h"
#include "sim/demonstrator.h"
#include "sim/scene.h"

namespace agrl::task {

/// How the demonstrator picks among several disks D_q allows (task 2).
enum class DiskOrder {
  /// One at random, kept until q changes: varied demonstrations.
  kRandom,
  /// The first in the order red, green, blue: the choice is a function of q.
  kFixed,
  /// The first disk of the shortest tour through the automaton (straight
  /// lines from the gripper, disk to disk, to qf): a function of q and the
  /// disks' positions, and the quickest route. But not a continuous one:
  /// the first disk flips where two tours are about as long, which cloning
  /// learns poorly, so training demonstrations use kFixed (docs/learning.md,
  /// "Choices the code makes").
  kShortest,
};

/// The most transitions from q0 to qf without revisiting a state
/// (self-loops aside): the visits a task asks for at most (3 for both of
/// the paper's tasks).
int ProgressSteps(const fsa::Automaton& a);

/// The region an atom is about: the region of its name, else the one whose
/// features its definition uses (-1: none, or several).
int RegionOfAtom(fsa::Formula atom, const sim::SceneSpec& scene);

/// Follows the task's automaton: in state q, head for a region named by a
/// product of D_q with one positive literal (in the DiskOrder's way, not the
/// nearest: cloning stalls where two are about equally near); done at qf.
class AutomatonChooser : public sim::RegionChooser {
 public:
  AutomatonChooser(const fsa::Automaton& a, const sim::SceneSpec& scene,
                   const std::vector<std::string>& features, DiskOrder order = DiskOrder::kRandom);
  void Reset(const double* features) override;
  void Observe(const double* features) override;
  int Choose(std::mt19937_64& rng) override;
  /// The scene's obstacles and the regions whose atoms the chosen product
  /// of D_q negates (other than the target).
  void Avoid(std::vector<int>* regions) const override;
  int q() const { return q_; }

 private:
  std::vector<int> Candidates(int q) const;
  /// The length of the shortest tour from `at` (relative to the gripper)
  /// that takes the automaton from q to qf by visiting disks; its first disk
  /// in *first (-1 when there is none: +infinity).
  double Tour(int q, const Eigen::Vector3d& at, int depth, int* first);

  const fsa::Automaton& automaton_;
  const sim::SceneSpec& scene_;
  fsa::AtomEvaluator atoms_;
  std::vector<double> rho_, features_, hypothetical_;
  std::vector<int> atom_region_;             // the region each atom is about (-1: none)
  std::vector<int> dist_index_, rel_index_;  // dist_<region>, <region>_x (-1: absent)
  int q_ = 0, target_ = -1;
  DiskOrder order_ = DiskOrder::kRandom;
};

}  // namespace agrl::task
