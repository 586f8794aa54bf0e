#pragma once
// The composition root's view of the worlds: making them, finding assets,
// and the automaton-driven region chooser the demonstrator follows.

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fsa/automaton.h"
#include "fsa/robustness.h"
#include "sim/demo_file.h"
#include "sim/demonstrator.h"
#include "sim/world.h"

namespace agrl::app {

/// "arm" or "point"; InputError when the arm's URDF cannot be loaded.
std::unique_ptr<sim::World> MakeWorld(const std::string& env, int horizon);
/// A file under assets/: relative to the working directory, else to the source tree.
std::string AssetPath(const std::string& relative);
/// The observation groups of a world (robomimic obs keys).
std::vector<sim::ObsKey> ObsKeys(const sim::World& world);

/// Follows the task's automaton: in state q, head for a disk named by a
/// product of D_q with one positive literal (random among several: any
/// order for task 2); done at qf.
class AutomatonChooser : public sim::RegionChooser {
 public:
  /// `fixed_order`: of the disks D_q allows, the first (red, green, blue),
  /// so that the choice is a function of q (demonstrations a policy can
  /// clone); otherwise one at random, kept until q changes (varied
  /// demonstrations). Measured on the point world, task 2: choosing the
  /// nearest disk instead makes cloning stall where two disks are about
  /// equally near (the cloned actions average to zero there): 0-10 %.
  AutomatonChooser(const fsa::Automaton& a, const std::vector<std::string>& features, bool fixed_order = false);
  void Reset(const double* features) override;
  void Observe(const double* features) override;
  int Choose(std::mt19937_64& rng) override;
  int q() const { return q_; }

 private:
  const fsa::Automaton& automaton_;
  fsa::AtomEvaluator atoms_;
  std::vector<double> rho_;
  std::vector<int> atom_disk_;
  int q_ = 0, target_ = -1;
  bool fixed_order_ = false;
};

/// The formula of a demonstration file, parsed with the file's own
/// predicates (InputError with carets when they do not parse).
struct FileTask {
  fsa::PredicateTable predicates;
  fsa::Formula formula;
};
std::unique_ptr<FileTask> TaskOfDemoFile(const sim::DemoFile& file, const std::string& path);

/// q (the automaton run) and r_t = rho(s_{t+1}, D_{q_t}) (rho_max 1) of a demo.
void AnnotateDemo(const fsa::Automaton& a, const std::vector<std::string>& features,
                  sim::DemoRecord* demo);
/// Boolean semantics of phi on a features matrix (rows = states).
bool Satisfies(fsa::Formula phi, const std::vector<std::string>& names, const Eigen::MatrixXd& features);

}  // namespace agrl::app
