// agrl demos generate|info|import and agrl rollout: the sim worlds, the
// scripted demonstrator and demonstration files, checked with fsa.

#include "app/task/demos.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>

#include "app/task/io.h"
#include "app/task/run_config.h"
#include "app/task/scene_file.h"
#include "app/task/task.h"
#include "app/task/worlds.h"
#include "base/printable.h"
#include "base/report.h"
#include "base/seeds.h"
#include "fsa/export.h"
#include "fsa/robustness.h"
#include "media/media.h"
#include "sim/demo_file.h"
#include "sim/demonstrator.h"

namespace agrl::app {

void RunGenerate(const GenerateArgs& args) {
  if (args.preset.empty() && !args.config.empty())
    throw InputError("error: --config " + args.config +
                     " chooses a training run's demonstrations: give --preset too");
  CheckWritable(args.out);
  TaskWorld tw = LoadTaskWorld(args.task, args.env, 100000);
  const Task& task = tw.task;
  const std::string env = task.env;
  std::unique_ptr<sim::World>& world = tw.world;
  fsa::Automaton a = fsa::Automaton::Build(task.formula());
  DemoGeneration g;
  if (args.preset.empty()) {
    g.n = args.n > 0 ? args.n : 50;
    g.seed_base = args.seed;
    g.max_attempts = 2 * g.n + 10;
  } else {
    // The run's options, resolved as `agrl train` resolves them.
    RunRequest q;
    q.preset = args.preset;
    q.num_demos = args.n;
    q.config = args.config;
    RunConfig rc = ResolveRunConfig(task, a, q);
    g = TrainingDemoGeneration(rc.demo, rc.demo_order, rc.num_demos, args.seed);
  }
  int dropped = 0;
  media::InstallInterruptHandler();  // SIGINT, SIGTERM, SIGHUP: stop cleanly, write nothing
  g.stop = [] { return media::Interrupted(); };
  g.out = args.out;
  g.progress = true;
  DemoFailures failures;
  sim::DemoFile file = GenerateDemos(task, *world, a, g, &dropped, &failures);
  try {
    sim::WriteDemoFile(args.out, file);
  } catch (const sim::DemoFileError& e) {
    throw InputError(e);
  }
  double mean = 0;
  for (const auto& d : file.demos) mean += d.length();
  mean /= static_cast<double>(file.demos.size());
  base::Out() << "wrote " << file.demos.size() << " demonstrations of " << file.formula << " ("
              << env << ", mean " << mean * world->control_period() << " s) to "
              << base::Printable(args.out) << "\n";
  if (!args.preset.empty())
    base::Out() << "state feedback, as agrl train --preset " << args.preset << " --seed "
                << args.seed << (args.config.empty() ? "" : " --config " + args.config)
                << (args.n > 0 ? " --num-demos " + std::to_string(args.n) : "")
                << " generates them (its demos.h5)\n";
  base::Out() << "dropped " << dropped << " of " << file.demos.size() + dropped
              << " that did not satisfy the task\n";
  if (dropped > 0) base::Out() << failures.Describe(*world, g.config.max_steps);
}

namespace {

sim::DemoFile ReadDemos(const std::string& path) {
  try {
    return sim::ReadDemoFile(path);
  } catch (const sim::DemoFileError& e) {
    throw InputError(e);
  }
}

}  // namespace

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
    base::Out() << "{\"demos\": " << f.demos.size() << ", \"satisfied\": " << satisfied
                << ", \"lengths\": [";
    for (size_t i = 0; i < lengths.size(); ++i) base::Out() << (i ? ", " : "") << lengths[i];
    base::Out() << "], \"formula\": " << fsa::JsonString(f.formula) << "}\n";
    return;
  }
  int total = 0, lo = lengths[0], hi = lengths[0];
  for (int l : lengths) total += l, lo = std::min(lo, l), hi = std::max(hi, l);
  base::Out() << "file        " << base::Printable(path) << "\nenv         " << f.env
              << "\nformula     " << f.formula << "\ndemos       " << f.demos.size() << " ("
              << total << " steps; lengths " << lo << ".." << hi << ", mean "
              << static_cast<double>(total) / static_cast<double>(lengths.size())
              << ")\nsatisfied   " << satisfied << " of " << f.demos.size() << "\n";
}

namespace {

// CSV import: one row per state: demo, the robot (j0..j6 or x, y, z), the
// disks (red_x .. blue_z, world frame), the action (a0 ..).
}  // namespace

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
  sim::DemoFile file = NewDemoFile(task, *world, out);
  const int no = world->observation_size(), nf = static_cast<int>(world->feature_names().size());
  std::vector<double> obs(no), feat(nf);
  for (int start = 0; start < rows.num_steps();) {
    int end = start;
    while (end < rows.num_steps() && rows.at(end, 0) == rows.at(start, 0)) ++end;
    int n = end - start;  // states; n - 1 transitions
    if (n < 2)
      throw InputError(csv + ": error: demo " +
                       std::to_string(static_cast<long>(rows.at(start, 0))) + " has " +
                       std::to_string(n) + " row; a demonstration needs at least 2 states");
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
    throw InputError(e);
  }
  int satisfied = 0;
  for (const auto& d : file.demos)
    satisfied += Satisfies(task.formula(), file.feature_names, d.features);
  base::Out() << "imported " << file.demos.size() << " demonstrations (" << satisfied << " satisfy "
              << file.formula << ") to " << base::Printable(out) << "\n";
}

void RunRollout(const RolloutArgs& args) {
  CheckWritable(args.csv);
  TaskWorld tw = LoadTaskWorld(args.task, args.env);
  const Task& task = tw.task;
  const std::string env = task.env;
  std::unique_ptr<sim::World>& world = tw.world;
  fsa::Automaton a = fsa::Automaton::Build(task.formula());
  fsa::AtomEvaluator atoms(a.atoms(), world->feature_names());
  world->Reset(args.seed);
  std::mt19937_64 rng(base::SeedFor(base::Stream::kRollout, args.seed));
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
  base::Out() << "wrote " << world->step_count() + 1 << " states of one " << env << " episode to "
              << args.csv << "\n";
}

}  // namespace agrl::app
