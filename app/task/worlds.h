#pragma once
// The composition root's view of the worlds: making them, finding assets,
// and the automaton-driven region chooser the demonstrator follows.

#include <Eigen/Core>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fsa/automaton.h"
#include "fsa/robustness.h"
#include "learn/env.h"
#include "sim/demo_file.h"
#include "sim/demonstrator.h"
#include "sim/world.h"

namespace agrl::app {
struct Task;
}

namespace agrl::app {

/// The paper's scene with the arm ("arm") or the point robot ("point");
/// InputError when the arm's URDF cannot be loaded.
std::unique_ptr<sim::World> MakeWorld(const std::string& env, int horizon);
/// The world of a scene; InputError naming the scene when it cannot be built.
std::unique_ptr<sim::World> WorldOf(const sim::SceneSpec& scene);
/// agrl's data directory (presets.yaml, robots/, scenes/, tasks/): the
/// one SetDataDir() set, else ../share/agrl beside the executable, else
/// $AGRL_DATA_DIR. InputError
/// saying where it looked when neither holds it.
std::string DataDir();
/// Makes DataDir() return `dir` (checked like AGRL_DATA_DIR): for a host
/// that is not agrl's executable, such as the Python module.
void SetDataDir(const std::string& dir);
/// A file in the data directory, e.g. DataPath("tasks/task1.yaml").
std::string DataPath(const std::string& relative);

/// learn::Env over a sim world (which it does not own).
class WorldEnv final : public learn::Env {
 public:
  explicit WorldEnv(sim::World* w) : w_(w) {}
  int observation_size() const override { return w_->observation_size(); }
  int action_size() const override { return w_->action_size(); }
  double action_limit() const override { return w_->action_limit(); }
  const std::vector<std::string>& feature_names() const override { return w_->feature_names(); }
  int horizon() const override { return w_->horizon(); }
  void Reset(uint64_t seed) override { w_->Reset(seed); }
  learn::EnvStep Step(const double* a) override {
    sim::StepResult r = w_->Step(a);
    return {r.terminated, r.truncated};
  }
  void Observe(double* o) const override { w_->Observe(o); }
  void Features(double* f) const override { w_->Features(f); }

 private:
  sim::World* w_;
};

/// How the demonstrator picks among several disks D_q allows (task 2).
enum class DiskOrder {
  /// One at random, kept until q changes: varied demonstrations.
  kRandom,
  /// The first in the order red, green, blue: the choice is a function of q.
  kFixed,
  /// The first disk of the shortest tour through the automaton (straight
  /// lines from the gripper, disk to disk, to qf): a function of q and the
  /// disks' positions, and the quickest route. But not a continuous one:
  /// the first disk flips where two tours are about as long. Arm, task 2,
  /// 150k steps, seed 1: 6-14 % success (kFixed: 100 %), so training
  /// demonstrations use kFixed (`demo_order: shortest` to try it).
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
/// product of D_q with one positive literal; done at qf. Measured on the
/// point world, task 2: choosing the nearest allowed disk makes cloning stall
/// where two disks are about equally near (the cloned actions average to
/// zero there): 0-10 %.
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

/// The formula of a demonstration file, parsed with the file's own
/// predicates (InputError with carets when they do not parse).
struct FileTask {
  fsa::PredicateTable predicates;
  fsa::Formula formula;
};
std::unique_ptr<FileTask> TaskOfDemoFile(const sim::DemoFile& file, const std::string& path);

/// How to generate demonstrations: `n` kept, demonstration i seeded
/// `seed_base + seed_step * i`, at most `max_attempts` tried.
struct DemoGeneration {
  int n = 50;
  uint64_t seed_base = 0, seed_step = 1;
  int max_attempts = 110;
  /// Fewer than n satisfied in max_attempts: InputError ("the demonstrator
  /// cannot do this task"); otherwise keep what there is.
  bool require_all = true;
  sim::DemonstratorConfig config;
  DiskOrder order = DiskOrder::kRandom;
  /// Polled between demonstrations: true stops with an InputError
  /// ("interrupted ..."), nothing returned (e.g. after SIGINT).
  std::function<bool()> stop;
  /// Where the file will be written: the recorded scene's paths are
  /// relative to its directory (absolute when empty).
  std::string out;
  /// A progress line on stderr while they are made (when it is a terminal).
  bool progress = false;
};

/// The demonstrations `agrl train --seed train_seed` generates when it is
/// given no --demos file: `n` made with `dc` (a run's RunConfig::demo, in
/// the state-feedback style, with its demo_* options), seeded from the
/// run's seed, keeping those that satisfy the task among 3 n tried.
/// `agrl demos generate --preset` uses it too, so that the file it writes
/// is the run's demos.h5.
DemoGeneration TrainingDemoGeneration(const sim::DemonstratorConfig& dc, const std::string& order,
                                      int n, uint64_t train_seed);

/// A demonstration file of the task in `world` with no demonstrations yet:
/// env, formula, predicates, the resolved scene (the robot file's hash
/// included), robomimic's env_args, obs keys and features. The scene's paths
/// are relative to the directory of `out`, the file it will be written to
/// (absolute when `out` is empty), so a moved copy of the demonstrations and
/// the robot they name still reads.
sim::DemoFile NewDemoFile(const Task& task, const sim::World& world, const std::string& out = "");

/// What stopped the demonstrations that did not satisfy the task: per
/// region they were heading for, how many, the closest approach and what
/// stopped them; and those that finished in the automaton's trap.
struct DemoFailures {
  struct Region {
    int count = 0;
    double closest = 1e300;  ///< m, to the region's surface
    std::map<sim::DemoStop, int> stops;
    std::map<int, int> limit_joints;  ///< action component -> demonstrations stopped at its limit
  };
  std::map<int, Region> regions;  ///< by region index
  int trap = 0;                   ///< finished in the automaton's trap
  int stuck = 0;                  ///< finished where the demonstrator knows no region to visit next
  int total() const;
  /// A failed demonstration; `chooser_q`: the automaton state it ended in
  /// when the chooser said done (-1 when it did not).
  void Add(const sim::Trajectory& t, int chooser_q, const fsa::Automaton& a);
  /// Lines for a person: what stopped them, with the counts, then what to
  /// change (robot.home, a sample box, robot.tip_offset); `max_steps`:
  /// the demonstrator's (for the advice on timeouts).
  std::string Describe(const sim::World& world, int max_steps) const;
};

/// Scripted demonstrations of the task in `world` (whose horizon does not
/// stop them), each checked against the formula and annotated with the
/// automaton's run; a file ready to write, with the resolved scene.
/// `dropped` counts those that did not satisfy the task, `failures` says
/// why. None satisfied (or fewer than n when g.require_all): InputError
/// with the failures described.
sim::DemoFile GenerateDemos(const Task& task, sim::World& world, const fsa::Automaton& a,
                            const DemoGeneration& g, int* dropped = nullptr,
                            DemoFailures* failures = nullptr);

/// q (the automaton run) and r_t = rho(s_{t+1}, D_{q_t}) (rho_max 1) of a demo.
void AnnotateDemo(const fsa::Automaton& a, const std::vector<std::string>& features,
                  sim::DemoRecord* demo);
/// Boolean semantics of phi on a features matrix (rows = states).
bool Satisfies(fsa::Formula phi, const std::vector<std::string>& names,
               const Eigen::MatrixXd& features);

}  // namespace agrl::app
