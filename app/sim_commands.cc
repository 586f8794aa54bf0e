// agrl demos generate|info|import and agrl rollout: the sim worlds, the
// scripted demonstrator and demonstration files, checked with fsa.

#include <algorithm>
#include <CLI/CLI.hpp>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <sstream>

#include "app/commands.h"
#include "app/io.h"
#include "app/scene_file.h"
#include "app/task.h"
#include "app/worlds.h"
#include "fsa/export.h"
#include "fsa/robustness.h"
#include "sim/demo_file.h"
#include "sim/demonstrator.h"

namespace agrl::app {

std::unique_ptr<sim::World> MakeWorld(const std::string& env, int horizon) {
  sim::SceneSpec scene = env == "point" ? sim::PaperScene(sim::RobotSpec::Type::kPoint)
                                        : sim::PaperScene(sim::RobotSpec::Type::kUrdf,
                                                          AssetPath("assets/robots/baxter_arm/baxter_arm.urdf"));
  scene.horizon = horizon;
  return WorldOf(scene);
}

std::unique_ptr<sim::World> WorldOf(const sim::SceneSpec& scene) {
  try {
    return sim::MakeWorld(scene);
  } catch (const sim::ModelError& e) {
    throw InputError(e.what());
  } catch (const sim::SceneError& e) {
    throw InputError(e.what());
  }
}

std::string AssetPath(const std::string& relative) {
  // Relative to the working directory, else to the source tree agrl was built from.
  std::ifstream probe(relative);
  if (probe) return relative;
  return std::string(AGRL_SOURCE_DIR) + "/" + relative;
}

std::vector<sim::ObsKey> ObsKeys(const sim::World& w) {
  std::vector<sim::ObsKey> keys;
  if (w.name() == "arm") {
    keys.push_back({"joint_pos", w.action_size()});
  } else {
    keys.push_back({"gripper_pos", 3});
  }
  for (const auto& r : w.scene().regions) keys.push_back({r.name + "_rel", 3});
  return keys;
}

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
    : automaton_(a), scene_(scene), atoms_(a.atoms(), features), rho_(a.atoms().size() + 1),
      features_(features.size()), hypothetical_(features.size()), order_(order) {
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
    if (positives == 1 && disk >= 0 && std::find(candidates.begin(), candidates.end(), disk) == candidates.end())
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
    if (dist_index_[c] < 0 || rel_index_[c] < 0) continue;  // the features do not say where the disk is
    // The features with the gripper at disk c: its distances and offsets to
    // every disk; the other features as they are now.
    Eigen::Vector3d pc(&features_[static_cast<size_t>(rel_index_[c])]);
    hypothetical_ = features_;
    for (int d = 0; d < nr; ++d) {
      if (dist_index_[d] < 0 || rel_index_[d] < 0) continue;
      Eigen::Vector3d rel = Eigen::Vector3d(&features_[static_cast<size_t>(rel_index_[d])]) - pc;
      hypothetical_[static_cast<size_t>(dist_index_[d])] = sim::RegionDistance(scene_.regions[d], rel);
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
      if ((c.care >> i & 1) && !(c.value >> i & 1) && atom_region_[i] >= 0 && atom_region_[i] != target_ &&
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

// Fills q (the automaton run) and the FSA rewards r_t = rho(s_{t+1}, D_{q_t}).
void AnnotateDemo(const fsa::Automaton& a, const std::vector<std::string>& features,
                  sim::DemoRecord* d) {
  fsa::AtomEvaluator atoms(a.atoms(), features);
  const int n = d->length();
  std::vector<double> rho(a.atoms().size() + 1), row(static_cast<size_t>(d->features.cols()));
  d->q.resize(n + 1);
  d->rewards.resize(n);
  int q = a.initial();
  for (int t = 0; t <= n; ++t) {
    for (int k = 0; k < d->features.cols(); ++k) row[k] = d->features(t, k);
    uint64_t letter = 0;
    atoms.Evaluate(row.data(), rho.data(), &letter);
    if (t > 0) d->rewards[t - 1] = a.Reward(d->q[t - 1], rho.data(), 1.0);
    q = a.Step(q, letter);
    d->q[t] = q;
  }
}

std::unique_ptr<FileTask> TaskOfDemoFile(const sim::DemoFile& f, const std::string& path) {
  auto t = std::make_unique<FileTask>();
  // The attribute is the JSON object PredicatesJson writes: "name": "definition" pairs.
  std::vector<std::string> parts;
  for (size_t i = 0; i < f.predicates.size(); ++i) {
    if (f.predicates[i] != '"') continue;
    size_t j = f.predicates.find('"', i + 1);
    if (j == std::string::npos) break;
    parts.push_back(f.predicates.substr(i + 1, j - i - 1));
    i = j;
  }
  for (size_t i = 0; i + 1 < parts.size(); i += 2) {
    auto errors = t->predicates.Define(parts[i], fsa::Source{path + " (predicates)", parts[i + 1]});
    if (!errors.empty()) throw InputError(fsa::FormatDiagnostics(fsa::Source{}, errors));
  }
  t->formula = ParseWithPredicates(f.formula, t->predicates, path + " (formula)").formula;
  return t;
}

bool Satisfies(fsa::Formula phi, const std::vector<std::string>& names, const Eigen::MatrixXd& features) {
  fsa::RobustnessEvaluator e(phi, names);
  return e.Satisfied(fsa::Trace(names, features));
}

namespace {

struct GenerateArgs {
  std::string task, out, env;
  int n = 50;
  uint64_t seed = 0;
};

void RunGenerate(const GenerateArgs& args) {
  CheckWritable(args.out);
  TaskWorld tw = LoadTaskWorld(args.task, args.env, 100000);
  const Task& task = tw.task;
  const std::string env = task.env;
  std::unique_ptr<sim::World>& world = tw.world;
  fsa::Automaton a = fsa::Automaton::Build(task.formula());
  AutomatonChooser chooser(a, world->scene(), world->feature_names());
  sim::DemoFile file;
  file.env = env;
  file.formula = task.formula().ToString();
  file.predicates = PredicatesJson(*task.predicates);
  file.env_args = "{\"env_name\": \"agrl-" + env + "\", \"type\": 4, \"env_kwargs\": {\"task\": " +
                  fsa::JsonString(args.task) + ", \"control_hz\": 20, \"horizon\": " +
                  std::to_string(task.horizon) + ", \"scene\": " + fsa::JsonString(SceneYaml(world->scene())) + "}}";
  file.obs_keys = ObsKeys(*world);
  file.scene = SceneYaml(world->scene());
  file.feature_names = world->feature_names();
  int dropped = 0;
  const int max_attempts = 2 * args.n + 10;
  for (int attempt = 0; static_cast<int>(file.demos.size()) < args.n; ++attempt) {
    if (attempt >= max_attempts)
      throw InputError("demos generate: only " + std::to_string(file.demos.size()) + " of " +
                       std::to_string(attempt) + " demonstrations satisfied " +
                       task.formula().ToString() + "; the demonstrator cannot do this task");
    sim::Trajectory tr = sim::Demonstrate(*world, args.seed + attempt, chooser);
    if (!tr.finished || tr.length() == 0 ||
        !Satisfies(task.formula(), world->feature_names(), tr.features)) {
      ++dropped;
      continue;
    }
    sim::DemoRecord d;
    d.observations = tr.observations;
    d.actions = tr.actions;
    d.states = tr.states;
    d.features = tr.features;
    AnnotateDemo(a, world->feature_names(), &d);
    file.demos.push_back(std::move(d));
  }
  try {
    sim::WriteDemoFile(args.out, file);
  } catch (const sim::DemoFileError& e) {
    throw InputError(e.what());
  }
  double mean = 0;
  for (const auto& d : file.demos) mean += d.length();
  mean /= static_cast<double>(file.demos.size());
  std::cout << "wrote " << file.demos.size() << " demonstrations of " << file.formula << " ("
            << env << ", mean " << mean * world->control_period() << " s) to " << args.out
            << "\ndropped " << dropped << " of " << file.demos.size() + dropped
            << " that did not satisfy the task\n";
}

sim::DemoFile ReadDemos(const std::string& path) {
  try {
    return sim::ReadDemoFile(path);
  } catch (const sim::DemoFileError& e) {
    throw InputError(e.what());
  }
}

void RunInfo(const std::string& path, bool json) {
  sim::DemoFile f = ReadDemos(path);
  auto task = TaskOfDemoFile(f, path);
  int satisfied = 0;
  std::vector<int> lengths;
  for (const auto& d : f.demos) {
    lengths.push_back(d.length());
    satisfied += Satisfies(task->formula, f.feature_names, d.features);
  }
  if (json) {
    std::cout << "{\"demos\": " << f.demos.size() << ", \"satisfied\": " << satisfied
              << ", \"lengths\": [";
    for (size_t i = 0; i < lengths.size(); ++i) std::cout << (i ? ", " : "") << lengths[i];
    std::cout << "], \"formula\": " << fsa::JsonString(f.formula) << "}\n";
    return;
  }
  int total = 0, lo = lengths[0], hi = lengths[0];
  for (int l : lengths) total += l, lo = std::min(lo, l), hi = std::max(hi, l);
  std::cout << "file        " << path << "\nenv         " << f.env << "\nformula     " << f.formula
            << "\ndemos       " << f.demos.size() << " (" << total << " steps; lengths " << lo
            << ".." << hi << ", mean " << static_cast<double>(total) / static_cast<double>(lengths.size())
            << ")\nsatisfied   " << satisfied << " of " << f.demos.size() << "\n";
}

// CSV import: one row per state: demo, the robot (j0..j6 or x, y, z), the
// disks (red_x .. blue_z, world frame), the action (a0 ..).
void RunImport(const std::string& csv, const std::string& task_path, const std::string& out,
               const std::string& env_flag) {
  CheckWritable(out);
  TaskWorld tw = LoadTaskWorld(task_path, env_flag, 100000);
  const Task& task = tw.task;
  const std::string env = task.env;
  std::unique_ptr<sim::World>& world = tw.world;
  fsa::Automaton a = fsa::Automaton::Build(task.formula());
  std::vector<std::string> expected = {"demo"};
  const int na = world->action_size(), nr = env == "arm" ? na : 3;
  const int nregions = world->num_regions();
  if (env == "arm") {
    for (int j = 0; j < na; ++j) expected.push_back("j" + std::to_string(j));
  } else {
    for (const char* c : {"x", "y", "z"}) expected.push_back(c);
  }
  for (const auto& r : world->scene().regions)
    for (const char* c : {"_x", "_y", "_z"}) expected.push_back(r.name + c);
  for (int k = 0; k < na; ++k) expected.push_back("a" + std::to_string(k));
  fsa::Trace rows = LoadTraceCsv(csv);  // numbers, rectangular, located errors
  if (rows.names() != expected) {
    std::string want;
    for (const auto& e : expected) want += (want.empty() ? "" : ",") + e;
    std::string got;
    for (const auto& e : rows.names()) got += (got.empty() ? "" : ",") + e;
    throw InputError(csv + ":1: error: header is '" + got + "', expected '" + want + "'");
  }
  sim::DemoFile file;
  file.env = env;
  file.formula = task.formula().ToString();
  file.predicates = PredicatesJson(*task.predicates);
  file.env_args = "{\"env_name\": \"agrl-" + env + "\", \"type\": 4, \"env_kwargs\": {\"scene\": " +
                  fsa::JsonString(SceneYaml(world->scene())) + "}}";
  file.obs_keys = ObsKeys(*world);
  file.scene = SceneYaml(world->scene());
  file.feature_names = world->feature_names();
  const int no = world->observation_size(), nf = static_cast<int>(world->feature_names().size());
  std::vector<double> obs(no), feat(nf);
  for (int start = 0; start < rows.num_steps();) {
    int end = start;
    while (end < rows.num_steps() && rows.at(end, 0) == rows.at(start, 0)) ++end;
    int n = end - start;  // states; n - 1 transitions
    if (n < 2)
      throw InputError(csv + ": error: demo " + std::to_string(static_cast<long>(rows.at(start, 0))) +
                       " has " + std::to_string(n) + " row; a demonstration needs at least 2 states");
    sim::DemoRecord d;
    d.observations.resize(n, no);
    d.features.resize(n, nf);
    d.actions.resize(n - 1, na);
    std::vector<double> state0 = world->SaveState();
    d.states.resize(n, static_cast<int>(state0.size()));
    for (int t = 0; t < n; ++t) {
      std::vector<double> s(state0.size(), 0.0);
      int r = start + t;
      for (int k = 0; k < nr; ++k) s[k] = rows.at(r, 1 + k);
      int disk_at = env == "arm" ? 2 * na : 3;
      for (int k = 0; k < 3 * nregions; ++k) s[disk_at + k] = rows.at(r, 1 + nr + k);
      s.back() = t;
      world->RestoreState(s);
      world->Observe(obs.data());
      world->Features(feat.data());
      for (int k = 0; k < no; ++k) d.observations(t, k) = obs[k];
      for (int k = 0; k < nf; ++k) d.features(t, k) = feat[k];
      for (size_t k = 0; k < s.size(); ++k) d.states(t, static_cast<int>(k)) = s[k];
      if (t + 1 < n)
        for (int k = 0; k < na; ++k) d.actions(t, k) = rows.at(r, 1 + nr + 3 * nregions + k);
    }
    AnnotateDemo(a, world->feature_names(), &d);
    file.demos.push_back(std::move(d));
    start = end;
  }
  try {
    sim::WriteDemoFile(out, file);
  } catch (const sim::DemoFileError& e) {
    throw InputError(e.what());
  }
  int satisfied = 0;
  for (const auto& d : file.demos) satisfied += Satisfies(task.formula(), file.feature_names, d.features);
  std::cout << "imported " << file.demos.size() << " demonstrations (" << satisfied
            << " satisfy " << file.formula << ") to " << out << "\n";
}

struct RolloutArgs {
  std::string task, env, policy = "random", csv;
  uint64_t seed = 0;
};

void RunRollout(const RolloutArgs& args) {
  CheckWritable(args.csv);
  TaskWorld tw = LoadTaskWorld(args.task, args.env);
  const Task& task = tw.task;
  const std::string env = task.env;
  std::unique_ptr<sim::World>& world = tw.world;
  fsa::Automaton a = fsa::Automaton::Build(task.formula());
  fsa::AtomEvaluator atoms(a.atoms(), world->feature_names());
  world->Reset(args.seed);
  std::mt19937_64 rng(args.seed * 7919 + 13);
  std::uniform_real_distribution<double> u(-world->action_limit(), world->action_limit());
  const int nf = static_cast<int>(world->feature_names().size());
  std::vector<double> f(nf), act(world->action_size(), 0.0), rho(a.atoms().size() + 1);
  std::ostringstream out;
  out.precision(17);
  out << "step";
  for (const auto& n : world->feature_names()) out << "," << n;
  out << ",q\n";
  int q = a.initial();
  for (int t = 0;; ++t) {
    world->Features(f.data());
    uint64_t letter = 0;
    atoms.Evaluate(f.data(), rho.data(), &letter);
    q = a.Step(q, letter);
    out << t;
    for (double v : f) out << "," << v;
    out << "," << a.states()[q].name << "\n";
    if (t == world->horizon()) break;
    if (args.policy == "random")
      for (double& v : act) v = u(rng);
    if (world->Step(act.data()).terminated) {
      world->Features(f.data());
      atoms.Evaluate(f.data(), rho.data(), &letter);
      q = a.Step(q, letter);
      out << t + 1;
      for (double v : f) out << "," << v;
      out << "," << a.states()[q].name << "\n";
      break;
    }
  }
  WriteFileAtomic(args.csv, out.str());
  std::cout << "wrote " << world->step_count() + 1 << " states of one " << env << " episode to "
            << args.csv << "\n";
}

}  // namespace

void RegisterSimCommands(CLI::App* app) {
  CLI::App* demos = app->add_subcommand("demos", "Generate, inspect and import demonstrations");
  demos->require_subcommand(1);
  auto g = std::make_shared<GenerateArgs>();
  CLI::App* gen = demos->add_subcommand("generate", "Scripted demonstrations of a task (HDF5)");
  gen->add_option("--task", g->task, "task file (YAML)")->required();
  gen->add_option("--n", g->n, "number of demonstrations to keep")->check(CLI::PositiveNumber);
  gen->add_option("--out", g->out, "output .h5 file")->required();
  gen->add_option("--seed", g->seed, "seed of the first demonstration");
  gen->add_option("--env", g->env, "arm or point (default: the task's)")->check(CLI::IsMember({"arm", "point"}));
  gen->callback([g] { RunGenerate(*g); });

  auto info_path = std::make_shared<std::string>();
  auto info_json = std::make_shared<bool>(false);
  CLI::App* info = demos->add_subcommand("info", "Count, lengths and satisfaction of a demo file");
  info->add_option("file", *info_path, "demo file (.h5)")->required();
  info->add_flag("--json", *info_json, "print JSON");
  info->callback([info_path, info_json] { RunInfo(*info_path, *info_json); });

  auto imp = std::make_shared<std::array<std::string, 4>>();
  CLI::App* im = demos->add_subcommand("import", "Hand-made demonstrations from CSV to HDF5");
  im->add_option("csv", (*imp)[0], "CSV: demo, robot state, disks (world frame), action")->required();
  im->add_option("--task", (*imp)[1], "task file")->required();
  im->add_option("--out", (*imp)[2], "output .h5 file")->required();
  im->add_option("--env", (*imp)[3], "arm or point (default: the task's)")->check(CLI::IsMember({"arm", "point"}));
  im->callback([imp] { RunImport((*imp)[0], (*imp)[1], (*imp)[2], (*imp)[3]); });

  auto r = std::make_shared<RolloutArgs>();
  CLI::App* ro = app->add_subcommand("rollout", "One episode's features per step, as CSV");
  ro->add_option("--task", r->task, "task file")->required();
  ro->add_option("--env", r->env, "arm or point")->check(CLI::IsMember({"arm", "point"}));
  ro->add_option("--policy", r->policy, "random or zero")->check(CLI::IsMember({"random", "zero"}));
  ro->add_option("--seed", r->seed, "episode seed");
  ro->add_option("--csv", r->csv, "output CSV")->required();
  ro->callback([r] { RunRollout(*r); });
}

}  // namespace agrl::app
