// A task in a world: making worlds from scenes, the automaton-guided
// region chooser the demonstrator follows, and demonstrations checked
// against the task's automaton.

#include "app/task/worlds.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "app/task/io.h"
#include "app/task/progress.h"
#include "app/task/scene_file.h"
#include "app/task/task.h"
#include "base/printable.h"
#include "base/report.h"
#include "base/seeds.h"
#include "fsa/export.h"
#include "fsa/robustness.h"
#include "fsa/run.h"

namespace agrl::app {

namespace fs = std::filesystem;

std::unique_ptr<sim::World> MakeWorld(const std::string& env, int horizon) {
  sim::SceneSpec scene = env == "point"
                             ? sim::PaperScene(sim::RobotSpec::Type::kPoint)
                             : sim::PaperScene(sim::RobotSpec::Type::kUrdf,
                                               DataPath("robots/baxter_arm/baxter_arm.urdf"));
  scene.horizon = horizon;
  return WorldOf(scene);
}

std::unique_ptr<sim::World> WorldOf(const sim::SceneSpec& scene) {
  try {
    return sim::MakeWorld(scene);
  } catch (const sim::ModelError& e) {
    throw InputError(e);
  } catch (const sim::SceneError& e) {
    throw InputError(e.what());
  }
}

namespace {
std::string& DataDirOverride() {
  static std::string dir;
  return dir;
}
}  // namespace

void SetDataDir(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::path(dir) / "presets.yaml", ec))
    throw InputError("error: " + base::Printable(dir) +
                     " is not agrl's data directory (expected presets.yaml, robots/, scenes/ and "
                     "tasks/ in it)");
  DataDirOverride() = fs::absolute(dir).lexically_normal().string();
}

std::string DataDir() {
  if (!DataDirOverride().empty()) return DataDirOverride();
  // Installed: <prefix>/share/agrl, and the executable is
  // <prefix>/libexec/agrl/agrl-full (or a program in <prefix>/bin). In the
  // build tree build/share/agrl links to the source's assets/, and every
  // executable there (agrl-full, the tests, the benchmarks) is one level
  // below build/.
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (!ec) {
    for (const fs::path& prefix :
         {exe.parent_path().parent_path(), exe.parent_path().parent_path().parent_path()}) {
      const fs::path beside = (prefix / "share" / "agrl").lexically_normal();
      if (fs::is_regular_file(beside / "presets.yaml", ec)) return beside.string();
    }
  }
  const char* env = std::getenv("AGRL_DATA_DIR");
  if (env != nullptr && *env != '\0') {
    if (!fs::is_regular_file(fs::path(env) / "presets.yaml", ec))
      throw InputError("error: AGRL_DATA_DIR=" + std::string(env) +
                       " is not agrl's data directory (expected presets.yaml, robots/, scenes/ "
                       "and tasks/ in it)");
    return fs::absolute(env).lexically_normal().string();
  }
  throw InputError("error: agrl's data directory was not found: not at " +
                   (ec ? std::string("../share/agrl beside the executable")
                       : (exe.parent_path().parent_path() / "share" / "agrl").string()) +
                   ", and AGRL_DATA_DIR is not set; reinstall agrl, or set AGRL_DATA_DIR to the "
                   "directory that holds presets.yaml, robots/, scenes/ and tasks/");
}

std::string DataPath(const std::string& relative) { return DataDir() + "/" + relative; }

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

DemoGeneration TrainingDemoGeneration(const sim::DemonstratorConfig& dc, const std::string& order,
                                      int n, uint64_t train_seed) {
  DemoGeneration g;
  g.n = n;
  g.seed_base = base::SeedFor(base::Stream::kDemo, train_seed);
  g.max_attempts = 3 * n;
  g.require_all = false;
  g.config = dc;
  g.order = order == "shortest" ? DiskOrder::kShortest
            : order == "random" ? DiskOrder::kRandom
                                : DiskOrder::kFixed;
  return g;
}

sim::DemoFile NewDemoFile(const Task& task, const sim::World& world, const std::string& out) {
  sim::DemoFile file;
  file.env = world.name();
  file.formula = task.formula().ToString();
  file.predicates = PredicatesJson(*task.predicates);
  std::string dir = out.empty() ? "" : std::filesystem::path(out).parent_path().string();
  if (!out.empty() && dir.empty()) dir = ".";
  file.scene = SceneYaml(world.scene(), dir);
  file.env_args = "{\"env_name\": \"agrl-" + file.env +
                  "\", \"type\": 4, \"env_kwargs\": {\"task\": " + fsa::JsonString(task.path) +
                  ", \"control_hz\": " + std::to_string(world.scene().control_hz) +
                  ", \"horizon\": " + std::to_string(task.horizon) +
                  ", \"scene\": " + fsa::JsonString(file.scene) + "}}";
  file.obs_keys = world.observation_keys();
  file.feature_names = world.feature_names();
  return file;
}

int DemoFailures::total() const {
  int n = trap + stuck;
  for (const auto& [i, r] : regions) n += r.count;
  return n;
}

void DemoFailures::Add(const sim::Trajectory& t, int chooser_q, const fsa::Automaton& a) {
  if (t.finished || t.target < 0) {
    ++(t.finished && chooser_q == a.trap_state() ? trap : stuck);
    return;
  }
  Region& r = regions[t.target];
  ++r.count;
  r.closest = std::min(r.closest, t.closest);
  ++r.stops[t.stop];
  if (t.stop == sim::DemoStop::kJointLimit) ++r.limit_joints[t.limit_joint];
}

std::string DemoFailures::Describe(const sim::World& world, int max_steps) const {
  auto joint = [&](int k) {
    const sim::RobotModel* m = world.model();
    if (m == nullptr || k < 0 || k >= static_cast<int>(world.actuated_dofs().size()))
      return "joint " + std::to_string(k);
    return m
        ->joints[static_cast<size_t>(
            m->dof_joint[static_cast<size_t>(world.actuated_dofs()[static_cast<size_t>(k)])])]
        .name;
  };
  auto metres = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g m", v);
    return std::string(b);
  };
  std::string what, change;
  auto advise = [&](const std::string& line) {
    if (change.find(line) == std::string::npos) change += "  - " + line + "\n";
  };
  for (const auto& [i, r] : regions) {
    const std::string name = base::Printable(world.scene().regions[static_cast<size_t>(i)].name);
    what += "  " + name + ": " + std::to_string(r.count) +
            " stopped on the way to it, closest approach " + metres(r.closest) + ":";
    bool first = true;
    for (const auto& [stop, n] : r.stops) {
      what += std::string(first ? " " : ", ") + std::to_string(n) + " ";
      first = false;
      switch (stop) {
        case sim::DemoStop::kJointLimit: {
          what += "at a joint limit (";
          bool f = true;
          for (const auto& [k, m] : r.limit_joints) {
            what += (f ? "" : ", ") + joint(k) + " " + std::to_string(m);
            f = false;
            advise("robot.home away from the limit of " + joint(k) + ", or a sample box for " +
                   name + " that does not take " + joint(k) + " to its limit");
          }
          what += ")";
          break;
        }
        case sim::DemoStop::kTable:
          what += "down on the table";
          advise("robot.home higher, or " + name +
                 " where the arm reaches it from above (the tip went down to the table)");
          break;
        case sim::DemoStop::kObstacle:
          what += "held up beside a region to pass over";
          advise("the sample box of " + name +
                 " or the region in the way moved, so the tip can pass over");
          break;
        case sim::DemoStop::kSingularity:
          what += "at a singularity";
          advise("robot.home with the elbow bent, or the sample box of " + name +
                 " nearer the robot (the arm ended stretched out or folded)");
          break;
        default:
          what += "timed out";
          if (r.closest < 0.02)
            advise("robot.tip_offset: the tip ends within " + metres(r.closest) + " of " + name +
                   " without getting in: is the tip point where the gripper touches?");
          else
            advise("the sample box of " + name +
                   " nearer the robot, or robot.home nearer it (a demonstration gives up after " +
                   std::to_string(max_steps) + " steps)");
          break;
      }
    }
    what += "\n";
  }
  if (trap > 0) {
    what += "  " + std::to_string(trap) +
            " finished in the automaton's trap: they touched what the task forbids\n";
    advise("regions the task forbids kept off the way between the others (or fewer of them)");
  }
  if (stuck > 0) {
    what += "  " + std::to_string(stuck) +
            " ended where the demonstrator knows no region to visit next (it visits one region at "
            "a time, and only regions the automaton's next states ask for)\n";
    advise(
        "a task whose every step is a visit to one region, or demonstrations of your own "
        "(agrl teleop, agrl demos import)");
  }
  return "what stopped the " + std::to_string(total()) + " that failed:\n" + what +
         "what to change:\n" + change;
}

sim::DemoFile GenerateDemos(const Task& task, sim::World& world, const fsa::Automaton& a,
                            const DemoGeneration& g, int* dropped, DemoFailures* failures) {
  AutomatonChooser chooser(a, world.scene(), world.feature_names(), g.order);
  sim::DemoFile file = NewDemoFile(task, world, g.out);
  DemoFailures why;
  int failed = 0, attempt = 0;
  ProgressLine progress("demonstrations", g.n, g.progress && base::Report().interactive());
  for (; static_cast<int>(file.demos.size()) < g.n && attempt < g.max_attempts; ++attempt) {
    progress.Update(static_cast<long>(file.demos.size()),
                    "tried " + std::to_string(attempt) + ", " + std::to_string(failed) + " failed");
    if (g.stop && g.stop())
      throw InputError("interrupted after " + std::to_string(file.demos.size()) + " of " +
                       std::to_string(g.n) + " demonstrations; nothing written");
    sim::Trajectory tr = sim::Demonstrate(
        world, g.seed_base + g.seed_step * static_cast<uint64_t>(attempt), chooser, g.config);
    if (!tr.finished || tr.length() == 0 ||
        !Satisfies(task.formula(), world.feature_names(), tr.features)) {
      ++failed;
      why.Add(tr, chooser.q(), a);
      continue;
    }
    sim::DemoRecord d{tr.observations, tr.actions, tr.states, tr.features, {}, {}};
    AnnotateDemo(a, world.feature_names(), &d);
    file.demos.push_back(std::move(d));
  }
  progress.Update(static_cast<long>(file.demos.size()),
                  "tried " + std::to_string(attempt) + ", " + std::to_string(failed) + " failed");
  progress.Done();
  if ((g.require_all || g.n > 0) && static_cast<int>(file.demos.size()) < (g.require_all ? g.n : 1))
    throw InputError("demos generate: only " + std::to_string(file.demos.size()) + " of " +
                     std::to_string(attempt) + " demonstrations satisfied " +
                     task.formula().ToString() + "; the demonstrator cannot do this task.\n" +
                     why.Describe(world, g.config.max_steps));
  if (dropped != nullptr) *dropped = failed;
  if (failures != nullptr) *failures = why;
  return file;
}

// Fills q (the automaton run) and the FSA rewards r_t = rho(s_{t+1}, D_{q_t}).
void AnnotateDemo(const fsa::Automaton& a, const std::vector<std::string>& features,
                  sim::DemoRecord* d) {
  fsa::AtomEvaluator atoms(a.atoms(), features);
  const int n = d->length();
  d->q.resize(n + 1);
  d->rewards.resize(n);
  // States s_0..s_n: the first n + 1 rows of the features.
  const fsa::Trace states =
      fsa::Trace::View(features, d->features.data(), n + 1, 1, d->features.rows());
  fsa::RunOver(a, atoms, states, [&](const fsa::RunStep& s) {
    if (s.t > 0) d->rewards[s.t - 1] = a.Reward(s.from, s.atom_rho.data(), 1.0);
    d->q[s.t] = s.to;
  });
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

bool Satisfies(fsa::Formula phi, const std::vector<std::string>& names,
               const Eigen::MatrixXd& features) {
  fsa::RobustnessEvaluator e(phi, names);
  return e.Satisfied(fsa::Trace(names, features));
}

}  // namespace agrl::app
