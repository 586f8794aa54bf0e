// agrl experiment --launcher slurm: the scripts of an experiment's runs and
// its aggregate, their submission, and the queue's view of them.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include "app/experiment/internal/experiment.h"
#include "app/experiment/slurm.h"
#include "app/experiment/training.h"
#include "app/task/internal/yaml.h"
#include "app/task/io.h"
#include "app/task/run_config.h"
#include "app/task/task.h"
#include "base/printable.h"
#include "base/report.h"
#include "fsa/automaton.h"

namespace agrl::experiment::internal {

using task::InputError;
using task::LoadTask;
using task::ReadFile;
using task::ReadYaml;
using task::ResolveRunConfig;
using task::RunRequest;
using task::Task;
using task::WriteFileAtomic;

namespace {

fs::path SubmissionsFile(const Plan& plan) { return plan.out / "slurm" / "submitted.yaml"; }

}  // namespace

std::vector<Submission> ReadSubmissions(const Plan& plan) {
  std::vector<Submission> subs;
  const fs::path file = SubmissionsFile(plan);
  if (!fs::exists(file)) return subs;
  try {
    for (const YAML::Node& n : ReadYaml(file.string())["submissions"]) {
      Submission s;
      s.runs = n["runs"].as<std::string>("");
      s.aggregate = n["aggregate"].as<std::string>("");
      if (n["indices"])
        for (const YAML::Node& i : n["indices"]) s.indices.push_back(i.as<int>());
      subs.push_back(s);
    }
  } catch (const YAML::Exception& e) {
    throw InputError(file.string() + ": error: " + e.what());
  }
  return subs;
}

namespace {

void WriteSubmissions(const Plan& plan, const std::vector<Submission>& subs) {
  // Job ids come from sbatch's output: the emitter quotes whatever it said.
  YAML::Emitter e;
  e << YAML::Comment("the Slurm jobs of this experiment, oldest first");
  e << YAML::BeginMap << YAML::Key << "submissions" << YAML::Value << YAML::BeginSeq;
  for (const Submission& s : subs) {
    e << YAML::BeginMap;
    e << YAML::Key << "runs" << YAML::Value << YAML::DoubleQuoted << s.runs;
    e << YAML::Key << "aggregate" << YAML::Value << YAML::DoubleQuoted << s.aggregate;
    e << YAML::Key << "indices" << YAML::Value << YAML::Flow << s.indices;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  WriteFileAtomic(SubmissionsFile(plan).string(), std::string(e.c_str()) + "\n");
}

}  // namespace

// What DIR/failed (written by runs.sbatch) says: "exit N in Slurm job J".
std::string FailureOf(const RunSpec& r) {
  try {
    YAML::Node f = ReadYaml((r.dir / "failed").string());
    const std::string code = f["exit_code"].as<std::string>("?");
    // bash's status of a process a signal ended is 128 + the signal.
    std::string how = "exit " + code;
    char* end = nullptr;
    const long status = std::strtol(code.c_str(), &end, 10);
    if (end != code.c_str() && *end == '\0' && status > 128 && status < 128 + 65) {
      const char* name = sigabbrev_np(static_cast<int>(status - 128));
      if (name != nullptr) how = "killed by SIG" + std::string(name) + " (exit " + code + ")";
    }
    return how + " in Slurm job " + base::Printable(f["job"].as<std::string>("?"));
  } catch (const YAML::Exception&) {
    return "an unreadable " + base::Printable((r.dir / "failed").string());
  } catch (const InputError&) {
    return "an unreadable " + base::Printable((r.dir / "failed").string());
  }
}

std::vector<RunState> RunStates(const Plan& plan, const std::vector<Submission>& subs,
                                std::string* queue_error) {
  std::vector<RunState> states(plan.runs.size());
  std::map<int, std::string> latest;  // index -> array job id of its latest submission
  for (const Submission& s : subs)
    for (int i : s.indices) latest[i] = s.runs;
  std::map<std::string, std::map<int, std::string>> queued;
  for (const auto& [i, id] : latest)
    if (!queued.count(id)) queued[id] = QueueStates(id, queue_error);
  for (size_t i = 0; i < plan.runs.size(); ++i) {
    const RunSpec& r = plan.runs[i];
    RunState& st = states[i];
    auto it = latest.find(static_cast<int>(i));
    std::string q;
    if (it != latest.end()) {
      const auto& m = queued[it->second];
      if (auto k = m.find(static_cast<int>(i)); k != m.end()) q = k->second;
    }
    if (fs::exists(r.dir / "done")) {
      st.state = "done";
    } else if (!q.empty()) {
      st.active = true;
      st.state = q == "PENDING" ? "queued" : q == "RUNNING" ? "running" : q;
      for (char& c : st.state) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      st.job = it->second + "_" + std::to_string(i);
      st.detail = "job " + st.job;
    } else if (fs::exists(r.dir / "failed")) {
      st.state = "failed";
      st.detail = FailureOf(r) + ", see " + (r.dir / "train.log").string();
    } else if (Resumable(r)) {
      st.state = "stopped";
      st.detail = "at a checkpoint; --resume continues it";
    } else {
      st.state = it == latest.end() ? "not submitted" : "not started";
    }
    if (st.state != "done" && st.state != "not submitted" && st.state != "not started" &&
        fs::exists(r.dir / "progress.csv")) {
      auto rows =
          ReadProgressCsv((r.dir / "progress.csv").string(), std::numeric_limits<long long>::max());
      if (!rows.empty())
        st.detail = std::to_string(rows.back().env_steps) + " env steps" +
                    (st.detail.empty() ? "" : "; " + st.detail);
    }
  }
  return states;
}

// `agrl experiment --resume` on an experiment submitted to Slurm: where every
// run and the aggregate stand.
void PrintStatus(const Plan& plan, const std::vector<Submission>& subs) {
  std::string queue_error;
  std::vector<RunState> states = RunStates(plan, subs, &queue_error);
  size_t width = std::string("aggregate").size();
  for (const RunSpec& r : plan.runs) width = std::max(width, r.name.size());
  auto line = [&](const std::string& name, const std::string& state, const std::string& detail) {
    std::string l = "  " + name + std::string(width + 2 - name.size(), ' ') + state;
    if (!detail.empty()) l += std::string(state.size() < 13 ? 14 - state.size() : 1, ' ') + detail;
    base::Out() << l << "\n";
  };
  base::Out() << plan.out.string() << ": " << plan.runs.size() << " runs, submitted to Slurm ("
              << subs.size() << (subs.size() == 1 ? " submission" : " submissions") << "; array "
              << (subs.back().runs.empty() ? std::string("none") : subs.back().runs)
              << ", aggregate " << subs.back().aggregate << ")\n";
  std::map<std::string, int> count;
  for (size_t i = 0; i < plan.runs.size(); ++i) {
    ++count[states[i].state];
    line(plan.runs[i].name, states[i].state, states[i].detail);
  }
  std::string agg = QueueState(subs.back().aggregate, &queue_error);
  for (char& c : agg) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool report = fs::exists(plan.out / "report.md");
  if (agg == "pending") agg = "queued";
  if (agg.empty()) agg = report ? "done" : "not in the queue";
  line("aggregate", agg, report ? (plan.out / "report.md").string() : "");
  std::string summary;
  for (const auto& [state, n] : count)
    summary += (summary.empty() ? "" : ", ") + std::to_string(n) + " " + state;
  base::Out() << summary << "\n";
  if (!queue_error.empty())
    base::Out() << "(the queue could not be asked: " << queue_error << ")\n";
  if (count["failed"] + count["stopped"] + count["not started"] > 0)
    base::Out() << "resubmit the runs that are neither done nor queued: agrl experiment --out "
                << plan.out.string() << " --resume --launcher slurm\n";
}

namespace {

// The wall time of one run, from its budget: generous, for a time limit.
// `cache`: the resolved budget per (task, method).
double EstimatedMinutes(const Plan& plan, const RunSpec& r,
                        std::map<std::pair<int, std::string>, long long>* cache) {
  auto& budgets = *cache;
  auto key = std::make_pair(r.task, r.method);
  auto it = budgets.find(key);
  if (it == budgets.end()) {
    Task task = LoadTask(r.task_path, plan.p.env);
    fsa::Automaton automaton = fsa::Automaton::Build(task.formula());
    it =
        budgets
            .emplace(key, ResolveRunConfig(task, automaton, RequestOf(r, plan.p)).train.total_steps)
            .first;
  }
  // About 1.5 ms per env step on the arm and 0.3 ms on the point world
  // (updates included, one core of this project's machine), doubled, plus
  // a quarter of an hour for the demonstrations, evaluations and videos.
  const double ms = plan.p.env == "point" ? 0.6 : 3.0;
  return 15 + static_cast<double>(it->second) * ms / 60000.0;
}

}  // namespace

// On a login node: writes DIR/slurm/{runs,aggregate}.sbatch and submits
// them (the aggregate after the array), unless --dry-run.
void SubmitToSlurm(const Plan& plan, const ExperimentArgs& a) {
  const fs::path dir = plan.out / "slurm";
  std::vector<Submission> subs = ReadSubmissions(plan);
  SlurmJob job;
  job.sbatch_lines = ParseSbatchArgs(a.sbatch_args);
  std::error_code ec;
  job.agrl = fs::canonical("/proc/self/exe", ec).string();
  if (ec)
    throw InputError("error: --launcher slurm: cannot resolve agrl's own path: " + ec.message());
  job.out = plan.out.string();
  for (const char* local : {"/tmp/", "/var/tmp/", "/dev/shm/", "/run/"})
    for (const std::string& path : {job.out + "/", job.agrl})
      if (path.rfind(local, 0) == 0)
        base::Note()
            << "warning: " << path.substr(0, path.size() - (path == job.agrl ? 0 : 1))
            << " is under " << local
            << ", which on most clusters is each machine's own: the compute nodes must see "
               "the same path\n";
  std::map<std::pair<int, std::string>, long long> budgets;
  for (const RunSpec& r : plan.runs) {
    SlurmRun s;
    s.name = r.name;
    s.dir = r.dir.string();
    s.train_args = TrainCommand(r, plan.p);
    s.minutes = EstimatedMinutes(plan, r, &budgets);
    job.runs.push_back(s);
  }
  job.aggregate_args = {"experiment",
                        "--preset",
                        a.preset,
                        "--tasks",
                        TasksOption(plan),
                        "--methods",
                        plan.p.methods,
                        "--env",
                        plan.p.env,
                        "--seeds",
                        std::to_string(plan.p.seeds),
                        "--first-seed",
                        std::to_string(a.first_seed),
                        "--eval-seed",
                        std::to_string(a.eval_seed),
                        "--episodes",
                        std::to_string(a.episodes)};
  if (a.steps > 0) {
    job.aggregate_args.push_back("--steps");
    job.aggregate_args.push_back(std::to_string(a.steps));
  }
  for (const char* w : {"--out", "", "--resume", "--aggregate"})
    job.aggregate_args.push_back(*w ? w : job.out);
  job.aggregate_minutes =
      10 + 0.2 * static_cast<double>(plan.runs.size()) * (1 + static_cast<double>(a.episodes) / 50);

  // The runs to submit: all, or (resuming) those neither done nor in the queue.
  std::vector<int> indices;
  std::string queue_error;
  std::vector<RunState> states = RunStates(plan, subs, &queue_error);
  if (!queue_error.empty() && !subs.empty())
    throw InputError(
        "error: --resume --launcher slurm: cannot tell which runs are still in the "
        "queue (" +
        queue_error + ")");
  for (size_t i = 0; i < plan.runs.size(); ++i)
    if (states[i].state != "done" && !states[i].active) indices.push_back(static_cast<int>(i));
  for (const RunSpec& r : plan.runs) {
    fs::create_directories(r.dir, ec);
    WriteMethodConfig(r.dir, Method(r.method));
  }
  fs::create_directories(dir / "logs", ec);
  if (ec) throw InputError("error: cannot create " + (dir / "logs").string() + ": " + ec.message());
  const fs::path runs_script = dir / "runs.sbatch", agg_script = dir / "aggregate.sbatch";
  if (!indices.empty()) WriteFileAtomic(runs_script.string(), RunsScript(job, indices));
  WriteFileAtomic(agg_script.string(), AggregateScript(job));
  // The aggregate waits for the new array and for every run still queued
  // from an earlier submission.
  std::string waits;
  for (const RunState& st : states)
    if (st.active) waits += ":" + st.job;
  if (a.dry_run) {
    base::Out() << "# --dry-run: nothing submitted. " << runs_script.string() << ":\n\n"
                << (indices.empty() ? std::string("(no runs to submit)\n")
                                    : ReadFile(runs_script.string()))
                << "\n# " << agg_script.string() << ":\n\n"
                << ReadFile(agg_script.string()) << "\n# would be submitted as:\n";
    if (!indices.empty()) base::Out() << "sbatch --parsable " << runs_script.string() << "\n";
    base::Out() << "sbatch --parsable"
                << (indices.empty() ? "" : " --dependency=afterok:<the runs' job id>") << " "
                << agg_script.string() << "\n";
    return;
  }
  Submission s;
  s.indices = indices;
  if (!indices.empty()) s.runs = Sbatch(runs_script.string());
  std::vector<std::string> dep;
  const std::string after =
      (s.runs.empty() ? waits.substr(std::min<size_t>(1, waits.size())) : s.runs + waits);
  if (!after.empty()) dep.push_back("--dependency=afterok:" + after);
  try {
    s.aggregate = Sbatch(agg_script.string(), dep);
  } catch (...) {
    subs.push_back(s);  // the array is in the queue: keep its id
    WriteSubmissions(plan, subs);
    throw;
  }
  subs.push_back(s);
  WriteSubmissions(plan, subs);
  base::Out() << "agrl experiment --launcher slurm: " << plan.runs.size() << " runs in "
              << plan.out.string() << "\n";
  if (!s.runs.empty())
    base::Out() << "  submitted job array " << s.runs << " (" << indices.size()
                << " runs: " << (dir / "runs.sbatch").string() << ")\n";
  else
    base::Out() << "  every run is done or in the queue: no runs submitted\n";
  base::Out() << "  submitted job " << s.aggregate << " (the aggregate"
              << (after.empty() ? "" : ", after " + after) << ": " << agg_script.string() << ")\n"
              << "  logs: " << (dir / "logs").string() << "/\n"
              << "  progress: agrl experiment --out " << plan.out.string() << " --resume\n";
}

}  // namespace agrl::experiment::internal
