// agrl experiment and agrl plot: the paper's comparison (tasks x methods x
// seeds) as `agrl train` runs in parallel, then evaluations, gnuplot
// figures, the steps-to-finish table, videos and a one-page report.

#include "app/experiment/experiment.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "app/experiment/internal/experiment.h"
#include "app/experiment/process.h"
#include "app/experiment/slurm.h"
#include "app/experiment/training.h"
#include "app/task/data_dir.h"
#include "app/task/internal/yaml.h"
#include "app/task/io.h"
#include "app/task/run_config.h"
#include "app/task/scene_file.h"
#include "app/task/setup.h"
#include "app/task/task.h"
#include "app/task/worlds.h"
#include "base/atomic_file.h"
#include "base/printable.h"
#include "base/report.h"
#include "base/seeds.h"
#include "fsa/export.h"
#include "learn/intervals.h"
#include "media/media.h"

namespace agrl::experiment {

using task::CheckWritable;
using task::ConfigDifferences;
using task::ConfigYaml;
using task::DataPath;
using task::InputError;
using task::LoadTask;
using task::LockHolder;
using task::PredicatesJson;
using task::ReadFile;
using task::ReadYaml;
using task::RefuseControlCharacters;
using task::RefuseLink;
using task::ResolvePreset;
using task::RunConfig;
using task::RunIdentity;
using task::RunRequest;
using task::SceneHash;
using task::SceneYaml;
using task::Task;
using task::WriteFileAtomic;

namespace internal {

// task1, task2: the paper's Table 1 (steps to finish); -1: not in the paper.
constexpr PaperRow kMethods[] = {
    {"ours", "Ours", 36.5, 34.3, "fsa", true},
    {"ours-no-demo", "Ours without demonstration", 35.7, 34.1, "fsa", false},
    {"shaped-demo", "Shaped reward with demonstration", 100, 93.2, "shaped", true},
    {"shaped-no-demo", "Shaped reward without demonstration", 99.6, 95.5, "shaped", false},
    {"ours-crm", "Ours with CRM", -1, -1, "fsa", true, "crm: true\n"},
    {"ours-no-crm", "Ours without CRM", -1, -1, "fsa", true, "crm: false\n"},
    {"ours-no-demo-no-crm", "Ours without demonstration or CRM", -1, -1, "fsa", false,
     "crm: false\n"},
    // The baseline made fair: ours' bonuses, and the sub-goals it has met observed.
    {"shaped-plus", "Shaped reward plus with demonstration", -1, -1, "shaped-plus", true},
    {"shaped-plus-no-demo", "Shaped reward plus without demonstration", -1, -1, "shaped-plus",
     false},
    // Ours with the paper's reward: no success or progress bonus.
    {"ours-no-bonus", "Ours without bonuses", -1, -1, "fsa", true,
     "success_bonus: 0\nprogress_bonus: 0\n"},
    {"ours-no-demo-no-bonus", "Ours without demonstration or bonuses", -1, -1, "fsa", false,
     "success_bonus: 0\nprogress_bonus: 0\n"},
};
const PaperRow& Method(const std::string& name) {
  for (const PaperRow& m : kMethods)
    if (name == m.method) return m;
  std::string names;
  for (const PaperRow& m : kMethods) names += std::string(names.empty() ? "" : ", ") + m.method;
  throw InputError("error: --methods: unknown method '" + name + "' (expected one of " + names +
                   ")");
}

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// --- progress.csv --------------------------------------------------------

struct Curve {
  std::vector<double> steps, rho_mean, rho_std, success;
};

Curve ReadProgress(const std::string& path) {
  Curve c;
  for (const learn::ProgressRow& r : ReadProgressCsv(path, std::numeric_limits<long long>::max())) {
    const double steps = static_cast<double>(r.env_steps);
    if (!c.steps.empty() && c.steps.back() == steps)
      continue;  // a closing evaluation repeating the last one
    c.steps.push_back(steps);
    c.rho_mean.push_back(r.eval.robustness_mean);
    c.rho_std.push_back(r.eval.robustness_std);
    c.success.push_back(r.eval.success_rate);
  }
  return c;
}

// Seeds of one (task, method) pooled: evaluation k of every run, the mean of
// the means, and the standard deviation over all their trajectories.
Curve Pool(const std::vector<Curve>& runs) {
  Curve p;
  if (runs.empty()) return p;
  size_t n = runs[0].steps.size();
  for (const Curve& c : runs) n = std::min(n, c.steps.size());
  for (size_t k = 0; k < n; ++k) {
    double steps = 0, mean = 0, second = 0, succ = 0;
    for (const Curve& c : runs) {
      steps += c.steps[k];
      mean += c.rho_mean[k];
      second += c.rho_std[k] * c.rho_std[k] + c.rho_mean[k] * c.rho_mean[k];
      succ += c.success[k];
    }
    const double r = static_cast<double>(runs.size());
    p.steps.push_back(steps / r);
    p.rho_mean.push_back(mean / r);
    p.rho_std.push_back(std::sqrt(std::max(0.0, second / r - (mean / r) * (mean / r))));
    p.success.push_back(succ / r);
  }
  return p;
}

// --- gnuplot ---------------------------------------------------------------

void RequireGnuplot() {
  ProcessSpec spec;
  spec.argv = {"gnuplot", "--version"};
  spec.quiet = true;
  if (!RunProcess(spec).ok())
    throw InputError(
        "error: gnuplot is not installed; the figures need it (Debian: apt-get install "
        "gnuplot-nox)");
}

// Why the figure gnuplot wrote at `path` is not whole ("" when it is): a
// PNG ends with its IEND chunk, an SVG with </svg>; the file is synced.
std::string FigureProblem(const std::string& path, const std::string& ext) {
  std::string bytes;
  try {
    bytes = ReadFile(path);
  } catch (const InputError&) {
    return "gnuplot wrote nothing";
  }
  static const std::string iend("IEND\xae\x42\x60\x82", 8);
  size_t end = bytes.find_last_not_of(" \n\r\t");
  const bool whole =
      ext == "png"
          ? bytes.size() > 8 && bytes.compare(0, 4, "\x89PNG") == 0 &&
                bytes.size() >= iend.size() &&
                bytes.compare(bytes.size() - iend.size(), iend.size(), iend) == 0
          : end != std::string::npos && end >= 5 && bytes.compare(end - 5, 6, "</svg>") == 0;
  int fd = open(path.c_str(), O_RDONLY);
  const bool synced = fd >= 0 && fsync(fd) == 0;
  const int sync_errno = errno;
  if (fd >= 0) close(fd);
  if (whole && synced) return "";
  struct statvfs v;
  if (statvfs(path.c_str(), &v) == 0 && v.f_bavail == 0) return std::strerror(ENOSPC);
  if (!synced) return std::strerror(sync_errno);
  return "gnuplot wrote an incomplete file (" + std::to_string(bytes.size()) + " bytes)";
}

std::string GnuplotString(std::string_view s) {
  // Single-quoted gnuplot strings have no escapes, and neither backquote nor
  // macro substitution happens inside them; control characters (a newline
  // would end the command) are written as their visible escapes. A quote
  // cannot be written inside one reliably (gnuplot 5.4 misreads '' after
  // another quote), so a string with quotes is a concatenation of
  // single-quoted pieces and "'" (a double-quoted string of one quote, in
  // which nothing else can be substituted).
  const std::string text = base::Printable(s, 4096);
  if (text.find('\'') == std::string::npos) return "'" + text + "'";
  std::string o = "(";
  size_t start = 0;
  while (true) {
    const size_t q = text.find('\'', start);
    o += "'" + text.substr(start, q == std::string::npos ? std::string::npos : q - start) + "'";
    if (q == std::string::npos) break;
    o += ".\"'\".";
    start = q + 1;
  }
  return o + ")";
}

std::string CsvField(std::string_view s) {
  // The figures' data files are split at commas by gnuplot, which knows no
  // CSV quoting: a comma or a control character in a name is shown as an
  // escape, the same in the data and in the script that selects it.
  std::string o;
  for (char c : base::Printable(s, 4096)) o += c == ',' ? std::string("\\x2c") : std::string(1, c);
  return o;
}

// Runs `script` (written beside the figure as <stem>.gp) for the png and svg
// terminals; each output is written to a temporary name and renamed.
// gnuplot is started with an argument vector in the figure's directory: no
// shell sees a name, and every name in the script is a GnuplotString.
void Gnuplot(const fs::path& stem, const std::string& body, const std::string& size) {
  const std::string name = stem.filename().string(), gp = stem.string() + ".gp";
  WriteFileAtomic(gp,
                  "# Regenerate in this directory with: gnuplot FILE.gp, or for SVG:\n"
                  "#   gnuplot -e \"term='svg'; out='FIGURE.svg'\" FILE.gp\n"
                  "if (!exists(\"term\")) term = 'pngcairo'\n"
                  "if (!exists(\"out\")) out = " +
                      GnuplotString("./" + name + ".png") +
                      "\n"
                      "set terminal @term size " +
                      size +
                      " font 'DejaVu Sans,11' noenhanced\n"
                      "set output out\nset datafile separator ','\n" +
                      body);
  const fs::path dir = stem.parent_path().empty() ? fs::path(".") : stem.parent_path();
  for (const char* ext : {"png", "svg"}) {
    const std::string term = std::string(ext) == "png" ? "pngcairo" : "svg";
    const std::string final_name = name + "." + ext;
    base::RemoveStaleTemporaries((dir / final_name).string());
    const std::string tmp = final_name + ".tmp." + std::to_string(getpid()),
                      log = name + ".gnuplot.log";
    // gnuplot opens its output by name: the temporary is made here first,
    // exclusively and not through a link, so gnuplot writes into agrl's own
    // file (a link planted at the name is refused).
    {
      std::string why;
      const int fd = base::CreateTemporary((dir / tmp).string(), &why);
      if (fd < 0)
        throw InputError("error: cannot write " + base::Printable((dir / final_name).string()) +
                         ": " + why);
      close(fd);
    }
    ProcessSpec spec;
    // "./": a script name that begins with - would be read as an option.
    // "./" before output and script: gnuplot pipes an output that begins
    // with | to a command, and reads a script name that begins with - as an
    // option.
    spec.argv = {"gnuplot", "-e", "term='" + term + "'; out=" + GnuplotString("./" + tmp),
                 "./" + name + ".gp"};
    spec.cwd = dir.string();
    spec.stderr_path = (dir / log).string();
    spec.quiet = true;
    const ProcessResult run = RunProcess(spec);
    if (!run.ok()) {
      fs::remove(dir / tmp);
      throw InputError("error: gnuplot failed on " + base::Printable(gp) + " (" + run.error +
                       "; its messages: " + base::Printable((dir / log).string()) + ")");
    }
    // gnuplot exits 0 even when its output could not be written (a full
    // disk leaves a truncated PNG): the figure must be whole before it
    // replaces the previous one.
    const std::string why = FigureProblem((dir / tmp).string(), ext);
    if (!why.empty()) {
      fs::remove(dir / tmp);
      fs::remove(dir / log);
      throw InputError("error: cannot write " +
                       base::Printable((dir / (name + "." + ext)).string()) + ": " + why +
                       "; the previous figure, if any, is unchanged");
    }
    fs::rename(dir / tmp, dir / final_name);
    fs::remove(dir / log);
  }
}

struct Series {
  std::string panel, label;  ///< panel: a task; label: a method
  Curve curve;
};

// gnuplot's xtics for env steps 0..max: at most 8 intervals of a round
// step (1, 2 or 5 times a power of ten), labelled exactly (140k, 1.4M;
// gnuplot's own '%.0s%c' prints 1.4M as 1M).
std::string StepTics(double max) {
  if (!(max > 0)) return "";
  const double p = std::pow(10.0, std::floor(std::log10(max)) - 1);
  // The smallest round step (1, 2 or 5 times a power of ten) that gives at
  // most 8 intervals; max / p < 100, so 50 p always does.
  double step = 50 * p;
  for (double m : {1.0, 2.0, 5.0, 10.0, 20.0}) {
    if (max / (m * p) <= 8) {
      step = m * p;
      break;
    }
  }
  auto label = [](double v) {
    char b[32];
    if (v >= 1e6)
      std::snprintf(b, sizeof b, "%gM", v / 1e6);
    else if (v >= 1e3)
      std::snprintf(b, sizeof b, "%gk", v / 1e3);
    else
      std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  std::string tics = "set xtics (";
  for (int k = 0; k * step <= max * (1 + 1e-9); ++k)
    tics += (k ? ", '" : "'") + label(k * step) + "' " +
            std::to_string(static_cast<long long>(std::llround(k * step)));
  return tics + ")\n";
}

// The paper's Figure 5: robustness mean +- std against env steps, one panel
// per task, one line per method; or (`success`) the evaluations' success
// rate, mean over seeds. Writes <stem>.csv, .gp, .png, .svg.
void PlotLearningCurves(const fs::path& stem, const std::vector<Series>& series,
                        bool success = false) {
  std::ostringstream csv;
  csv << "panel,method,env_steps,robustness_mean,robustness_std,success_rate\n";
  std::vector<std::string> panels, labels;
  for (const Series& s : series) {
    if (std::find(panels.begin(), panels.end(), s.panel) == panels.end()) panels.push_back(s.panel);
    if (std::find(labels.begin(), labels.end(), s.label) == labels.end()) labels.push_back(s.label);
    for (size_t k = 0; k < s.curve.steps.size(); ++k)
      csv << CsvField(s.panel) << "," << CsvField(s.label) << "," << s.curve.steps[k] << ","
          << s.curve.rho_mean[k] << "," << s.curve.rho_std[k] << "," << s.curve.success[k] << "\n";
  }
  WriteFileAtomic(stem.string() + ".csv", csv.str());
  const char* colors[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  double max_steps = 0;
  for (const Series& s : series)
    for (double x : s.curve.steps) max_steps = std::max(max_steps, x);
  std::ostringstream gp;
  // "./": a name that begins with $ would be read as a datablock, one that
  // begins with < as a command to run.
  const std::string data = GnuplotString("./" + stem.filename().string() + ".csv");
  gp << "set multiplot layout 1," << panels.size() << "\n"
     << "set xlabel 'env steps'\nset ylabel '"
     << (success ? "success rate (10-trial evaluations)" : "robustness of the task formula")
     << "'\nset grid\n"
     << (success ? "set yrange [0:1.05]\n" : "") << "set key below\nset autoscale xfix\n"
     << StepTics(max_steps) << "set style fill transparent solid 0.2 noborder\n";
  for (const std::string& panel : panels) {
    gp << "set title " << GnuplotString(panel) << "\nplot ";
    bool first = true;
    for (size_t m = 0; m < labels.size(); ++m) {
      bool has = false;
      for (const Series& s : series) has |= s.panel == panel && s.label == labels[m];
      if (!has) continue;
      const std::string sel = "(strcol(1) eq " + GnuplotString(CsvField(panel)) +
                              " && strcol(2) eq " + GnuplotString(CsvField(labels[m])) + ")";
      const char* color = colors[m % 6];
      if (!first) gp << ", \\\n     ";
      first = false;
      if (success) {
        gp << data << " skip 1 using 3:(" << sel
           << " ? $6 : NaN) with linespoints lw 2 pt 7 ps 0.5 lc rgb '" << color << "' title "
           << GnuplotString(labels[m]);
        continue;
      }
      gp << data << " skip 1 using 3:(" << sel << " ? $4-$5 : NaN):(" << sel
         << " ? $4+$5 : NaN) with filledcurves lc rgb '" << color << "' notitle, \\\n     " << data
         << " skip 1 using 3:(" << sel << " ? $4 : NaN) with linespoints lw 2 pt 7 ps 0.5 lc rgb '"
         << color << "' title " << GnuplotString(labels[m]);
    }
    gp << ", \\\n     " << (success ? "0.9" : "0") << " with lines dt 2 lc rgb '#555555' notitle\n";
  }
  gp << "unset multiplot\n";
  Gnuplot(stem, gp.str(), std::to_string(560 * panels.size()) + ",420");
}

// --- runs ------------------------------------------------------------------

// `env`: --env (empty: the arm).
Preset ExperimentPreset(const std::string& name, const std::string& env) {
  const std::string world = env.empty() ? "arm" : env;
  if (name == "paper")
    return {world, "paper", "ours,ours-no-demo,shaped-demo,shaped-no-demo", 1, 0, 0};
  if (name == "full") {
    // The CRM ablation with demonstrations flips the train preset's choice
    // for the world (ours-no-crm where it is on, ours-crm where it is off);
    // ours-no-demo-no-crm turns it off without them.
    const bool crm = ResolvePreset("fast", {world == "arm", true}).train.crm;
    // The fair baseline and the bonus ablation with demonstrations (150k
    // steps each on the arm): the report's reward table.
    const std::string methods = std::string("ours,ours-no-demo,shaped-demo,shaped-no-demo,") +
                                (crm ? "ours-no-crm" : "ours-crm") +
                                ",ours-no-demo-no-crm,shaped-plus,ours-no-bonus";
    return {world, "fast", methods, 3, 0, 0};
  }
  // With demonstrations agrl train's budget (150k steps on the arm); the
  // runs without them are cut to the same 150k, short of their preset's
  // budget: 16 runs in ~12 min on 2 cores.
  return {world, "fast", "ours,ours-no-demo,shaped-demo,shaped-no-demo", 2, 0, 150000};
}

// A run's --steps (-1: agrl train's default) and --end-after (0: none).
long long RunSteps(const Preset& p) { return p.steps > 0 ? p.steps : -1; }
long long RunEndAfter(const Preset& p, const PaperRow& m) {
  return p.steps == 0 && !m.demos ? p.no_demo_steps : 0;
}

// The ablations' overrides: the --config file agrl train gets (empty: none).
fs::path MethodConfig(const fs::path& run_dir, const PaperRow& m) {
  return m.config != nullptr ? run_dir / "method.yaml" : fs::path();
}
void WriteMethodConfig(const fs::path& run_dir, const PaperRow& m) {
  const fs::path path = MethodConfig(run_dir, m);
  if (!path.empty()) WriteFileAtomic(path.string(), m.config);
}

RunRequest RequestOf(const RunSpec& r, const Preset& p) {
  const PaperRow& m = Method(r.method);
  RunRequest q;
  q.preset = p.train_preset;
  q.demos = m.demos;
  q.shaped = task::IsShaped(m.reward);
  q.steps = RunSteps(p);
  q.end_after = RunEndAfter(p, m);
  return q;
}

TaskEntry TaskOf(const std::string& t) {
  TaskEntry e;
  if (t == "1" || t == "2") {
    e.key = "task" + t;
    e.label = "Task " + t;
    e.path = fs::absolute(DataPath("tasks/task" + t + ".yaml")).lexically_normal().string();
    e.paper = t == "1" ? 1 : 2;
    return e;
  }
  std::error_code ec;
  if (!fs::is_regular_file(t, ec))
    throw InputError("error: --tasks: '" + t + "' is neither 1, 2 nor a task file" +
                     (fs::is_directory(t, ec) ? " (a directory)" : ""));
  LoadTask(t);  // every error of the file now, before anything runs
  e.path = fs::absolute(t).lexically_normal().string();
  e.key = fs::path(t).stem().string();
  e.label = e.key;
  return e;
}

bool Finished(const RunSpec& r) { return fs::exists(r.dir / "done"); }

// A run that was started and stopped (interrupted, or killed after a
// checkpoint): `agrl train --resume` continues it.
bool Resumable(const RunSpec& r) {
  return fs::exists(r.dir / "config.yaml") && fs::exists(r.dir / "checkpoints" / "last.h5");
}

// `agrl train` for `r`, after the command name and without --out and
// --resume: what both launchers run.
std::vector<std::string> TrainCommand(const RunSpec& r, const Preset& p) {
  const PaperRow& m = Method(r.method);
  std::vector<std::string> args = {"--task",   r.task_path,           "--env",    p.env,
                                   "--preset", p.train_preset,        "--reward", m.reward,
                                   "--seed",   std::to_string(r.seed)};
  if (!m.demos) args.push_back("--no-demos");
  if (RunSteps(p) > 0) {
    args.push_back("--steps");
    args.push_back(std::to_string(RunSteps(p)));
  }
  if (RunEndAfter(p, m) > 0) {
    args.push_back("--end-after");
    args.push_back(std::to_string(RunEndAfter(p, m)));
  }
  const fs::path method_config = MethodConfig(r.dir, m);
  if (!method_config.empty()) {
    args.push_back("--config");
    args.push_back(method_config.string());
  }
  return args;
}

// Starts `agrl train` for `r` with its output in train.log (appended to when
// resuming); returns the pid.
pid_t StartRun(const RunSpec& r, const Preset& p) {
  RefuseLink(r.dir.string());
  // A live writer (an orphan of an experiment that was killed, or a train
  // started by hand) keeps its run: nothing of it is touched.
  if (const std::string holder = LockHolder((r.dir / ".lock").string()); !holder.empty())
    throw InputError("error: " + base::Printable(r.dir.string()) +
                     " is being written by another agrl process (pid " + holder +
                     "); wait for it or stop it, then --resume again");
  const bool resume = Resumable(r);
  // A run killed before its first checkpoint starts again from nothing
  // (agrl train refuses a directory that holds a run without --resume).
  if (!resume) fs::remove_all(r.dir);
  fs::create_directories(r.dir);
  WriteMethodConfig(r.dir, Method(r.method));
  std::vector<std::string> args = {"agrl", "train"};
  for (std::string& w : TrainCommand(r, p)) args.push_back(std::move(w));
  args.push_back("--out");
  args.push_back(r.dir.string());
  if (resume) args.push_back("--resume");
  const std::string log = (r.dir / "train.log").string();
  std::vector<char*> argv;
  for (auto& w : args) argv.push_back(w.data());
  argv.push_back(nullptr);
  const int log_flags = O_WRONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC | (resume ? O_APPEND : O_TRUNC);
  const pid_t parent = getpid();
  pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    // Only async-signal-safe calls here. The trainer dies with the
    // experiment: a kill -9 of it sends each trainer SIGTERM, on which it
    // checkpoints and stops (and --resume continues it).
    if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent) _exit(127);
    const int fd = open(log.c_str(), log_flags, 0644);
    if (fd < 0 || dup2(fd, 1) < 0 || dup2(fd, 2) < 0) _exit(127);
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  return pid;
}

void RunAll(const std::vector<RunSpec>& runs, const Preset& p, const ExperimentArgs& a) {
  std::vector<const RunSpec*> todo;
  for (const RunSpec& r : runs) {
    if (Finished(r)) {
      base::Out() << "  " << r.name << ": finished earlier, skipped\n";
      continue;
    }
    todo.push_back(&r);
  }
  // A run that another process writes (an orphan of a killed experiment, a
  // train started by hand) is refused before any run starts.
  for (const RunSpec* r : todo)
    if (const std::string holder = LockHolder((r->dir / ".lock").string()); !holder.empty())
      throw InputError("error: " + base::Printable(r->dir.string()) +
                       " is being written by another agrl process (pid " + holder +
                       "); wait for it or stop it, then --resume again");
  std::map<pid_t, const RunSpec*> running;
  std::map<pid_t, std::chrono::steady_clock::time_point> started;
  size_t next = 0, ended = 0;
  std::vector<std::string> failed;
  bool forwarded = false;
  const auto begin = std::chrono::steady_clock::now();
  // "3 of 36, 14 min in": how far the whole experiment is.
  auto so_far = [&] {
    const long long min =
        std::chrono::duration_cast<std::chrono::minutes>(std::chrono::steady_clock::now() - begin)
            .count();
    return " (" + std::to_string(ended) + " of " + std::to_string(todo.size()) + ", " +
           std::to_string(min) + " min in)";
  };
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < a.jobs &&
           !media::Interrupted()) {
      const RunSpec* r = todo[next++];
      base::Out() << "  " << r->name << (Resumable(*r) ? ": resuming" : ": training")
                  << " (log: " << (r->dir / "train.log").string() << ")\n";
      pid_t pid = StartRun(*r, p);
      running[pid] = r;
      started[pid] = std::chrono::steady_clock::now();
    }
    if (running.empty()) break;
    if (media::Interrupted() && !forwarded) {
      // A signal sent to the experiment alone (kill PID, a scheduler) also
      // stops its runs, each at a checkpoint.
      for (const auto& [child, run] : running) kill(child, SIGTERM);
      forwarded = true;
    }
    int status = 0;
    pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const RunSpec* r = it->second;
    double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started[pid]).count();
    running.erase(it);
    ++ended;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      YAML::Emitter done;
      done << YAML::BeginMap << YAML::Key << "wall_seconds" << YAML::Value << secs << YAML::EndMap;
      WriteFileAtomic((r->dir / "done").string(), std::string(done.c_str()) + "\n");
      base::Out() << "  " << r->name << ": done in " << static_cast<int>(secs) << " s" << so_far()
                  << "\n";
    } else if (media::Interrupted() ||
               (WIFSIGNALED(status) && (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM ||
                                        WTERMSIG(status) == SIGHUP))) {
      // Stopped by a signal (the run checkpointed): not a failure.
      base::Out() << "  " << r->name << ": interrupted after " << static_cast<int>(secs)
                  << " s (its checkpoint continues it with --resume)\n";
    } else {
      failed.push_back(r->name);
      base::Out() << "  " << base::Printable(r->name) << ": FAILED, " << DescribeWaitStatus(status)
                  << " (see " << base::Printable((r->dir / "train.log").string()) << ")" << so_far()
                  << "\n";
    }
  }
  if (media::Interrupted()) throw InputError("interrupted: rerun with --resume to continue");
  if (!failed.empty()) {
    std::string list;
    for (const auto& f : failed) list += (list.empty() ? "" : ", ") + f;
    throw InputError("error: training failed for " + list +
                     "; rerun with --resume after fixing the cause");
  }
}

// --resume: every run that has begun must have been made with the options
// asked for now (else the report would describe runs made otherwise).
// Nothing runs before all of them are checked.
void CheckRecordedRuns(const std::vector<RunSpec>& runs, const std::vector<TaskEntry>& entries,
                       const Preset& p) {
  struct Expected {
    Task task;
    std::unique_ptr<fsa::Automaton> automaton;
  };
  std::map<int, Expected> tasks;
  std::string problems;
  int bad = 0;
  for (const RunSpec& r : runs) {
    const fs::path saved_path = r.dir / "config.yaml";
    if (!fs::exists(saved_path)) continue;
    auto it = tasks.find(r.task);
    if (it == tasks.end()) {
      Expected e;
      e.task = LoadTask(entries[static_cast<size_t>(r.task)].path, p.env);
      e.automaton = std::make_unique<fsa::Automaton>(fsa::Automaton::Build(e.task.formula()));
      it = tasks.emplace(r.task, std::move(e)).first;
    }
    const Expected& e = it->second;
    const PaperRow& m = Method(r.method);
    RunRequest q = RequestOf(r, p);
    q.config = MethodConfig(r.dir, m).string();  // written when the run started
    RunConfig rc = ResolveRunConfig(e.task, *e.automaton, q);
    RunIdentity id;
    id.task_path = r.task_path;
    id.env = e.task.env;
    id.reward = m.reward;
    id.preset = p.train_preset;
    id.seed = static_cast<unsigned long long>(r.seed);
    id.demos = m.demos ? "generated " + std::to_string(rc.num_demos) : "none";
    id.formula = e.task.formula().ToString();
    id.predicates = PredicatesJson(*e.task.predicates);
    id.scene_hash = SceneHash(SceneYaml(e.task.scene));
    std::vector<std::string> diff =
        ConfigDifferences(ReadFile(saved_path.string()), ConfigYaml(id, rc), {"demo_transitions"});
    if (diff.empty()) continue;
    if (++bad > 3) continue;
    problems += "\n  " + saved_path.string() + ":";
    for (const std::string& d : diff) problems += "\n    " + d;
  }
  if (bad > 0)
    throw InputError(
        "error: --resume: " + std::to_string(bad) +
        " of the experiment's runs were made with other " +
        "options than these; rerun with the options they were made with, or choose a new --out:" +
        problems + (bad > 3 ? "\n  (and " + std::to_string(bad - 3) + " more)" : ""));
}

struct RunResult {
  learn::EvalResult eval;    ///< on the held-out scenes (what the report's tables give)
  learn::EvalResult tuning;  ///< on the tuning scenes the presets were chosen on
  double wall_seconds = 0;
};

// The final policy of run r over `episodes` trials from world seed
// `first_scene` on, cached in r.dir/name (with every trial's outcome, in
// numbers that read back bit for bit: a resumed report is the same).
learn::EvalResult CachedEvaluation(const RunSpec& r, const std::string& name, int episodes,
                                   uint64_t first_scene) {
  const fs::path cache = r.dir / name;
  if (fs::exists(cache)) {
    YAML::Node y = ReadYaml(cache.string());
    if (y["episodes"] && y["episodes"].as<int>() == episodes && y["first_scene"] &&
        y["first_scene"].as<uint64_t>() == first_scene && y["success"] && y["steps"] &&
        y["success"].size() == static_cast<size_t>(episodes) &&
        y["steps"].size() == static_cast<size_t>(episodes)) {
      learn::EvalResult e;
      e.episodes = episodes;
      e.horizon = y["horizon"].as<int>();
      e.success_rate = y["success_rate"].as<double>();
      e.steps_to_finish_mean = y["steps_to_finish_mean"].as<double>();
      e.robustness_mean = y["robustness_mean"].as<double>();
      e.robustness_std = y["robustness_std"].as<double>();
      e.steps_all_mean = y["steps_all_mean"].as<double>();
      for (size_t k = 0; k < static_cast<size_t>(episodes); ++k) {
        learn::EpisodeOutcome o;
        o.success = y["success"][k].as<int>() != 0;
        o.steps = y["steps"][k].as<int>();
        e.outcomes.push_back(o);
      }
      return e;
    }
  }
  learn::EvalResult e = EvaluateRunDir(r.dir.string(), episodes, first_scene);
  YAML::Emitter y;
  y.SetDoublePrecision(17);
  y << YAML::BeginMap << YAML::Key << "episodes" << YAML::Value << episodes << YAML::Key
    << "first_scene" << YAML::Value << first_scene << YAML::Key << "horizon" << YAML::Value
    << e.horizon;
  for (const auto& [key, value] : {std::pair{"success_rate", e.success_rate},
                                   {"steps_to_finish_mean", e.steps_to_finish_mean},
                                   {"steps_all_mean", e.steps_all_mean},
                                   {"robustness_mean", e.robustness_mean},
                                   {"robustness_std", e.robustness_std}})
    y << YAML::Key << key << YAML::Value << value;
  y << YAML::Key << "success" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const learn::EpisodeOutcome& o : e.outcomes) y << (o.success ? 1 : 0);
  y << YAML::EndSeq << YAML::Key << "steps" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const learn::EpisodeOutcome& o : e.outcomes) y << o.steps;
  y << YAML::EndSeq << YAML::EndMap;
  WriteFileAtomic(cache.string(), std::string(y.c_str()) + "\n");
  return e;
}

// Run r's final policy on `episodes` held-out scenes of stream eval_seed,
// and on the tuning scenes (kTuningTrials), each cached in the run.
RunResult EvaluateRun(const RunSpec& r, int episodes, uint64_t eval_seed) {
  RunResult out;
  YAML::Node done = ReadYaml((r.dir / "done").string());
  out.wall_seconds = done["wall_seconds"] ? done["wall_seconds"].as<double>() : 0;
  out.eval = CachedEvaluation(r, "final_eval.yaml", episodes,
                              base::SeedFor(base::Stream::kHeldOut, eval_seed));
  out.tuning = CachedEvaluation(r, "final_eval_tuning.yaml", kTuningTrials,
                                base::SeedFor(base::Stream::kEvalCommand, 0));
  return out;
}

std::string Fixed(double v, int digits = 1) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// --- the plan ----------------------------------------------------------------

// The options of an experiment that --resume may leave out: those it was
// made with, from DIR/experiment.yaml; else the defaults.
ExperimentArgs WithRecordedOptions(const ExperimentArgs& args) {
  ExperimentArgs a = args;
  const fs::path file = fs::path(a.out) / "experiment.yaml";
  if (a.resume && fs::exists(file)) {
    try {
      YAML::Node y = ReadYaml(file.string());
      auto text = [&](std::string* v, const char* key) {
        if (v->empty() && y[key]) *v = y[key].as<std::string>();
      };
      auto number = [&](auto* v, const char* key) {
        using T = std::remove_pointer_t<decltype(v)>;
        if (*v == 0 && y[key]) *v = y[key].as<T>();
      };
      text(&a.preset, "preset");
      text(&a.tasks, "tasks");
      text(&a.methods, "methods");
      text(&a.env, "env");
      number(&a.seeds, "seeds");
      number(&a.steps, "steps");
      number(&a.episodes, "episodes");
      // Experiments from before held-out evaluation trained seeds from 0
      // and were evaluated on the tuning scenes (episodes: 50).
      auto signed_number = [&](long long* v, const char* key, long long before) {
        if (*v < 0) *v = y[key] ? y[key].as<long long>() : before;
      };
      signed_number(&a.first_seed, "first_seed", 0);
      signed_number(&a.eval_seed, "eval_seed", 0);
    } catch (const YAML::Exception& e) {
      throw InputError(file.string() + ":" + std::to_string(e.mark.line + 1) + ":" +
                       std::to_string(e.mark.column + 1) + ": error: " + e.msg +
                       " (the options this experiment was made with; pass them on the command "
                       "line instead)");
    }
  }
  if (a.preset.empty()) a.preset = "quick";
  if (a.tasks.empty()) a.tasks = "1,2";
  if (a.episodes == 0) a.episodes = kHeldOutTrials;
  if (a.first_seed < 0) a.first_seed = kFirstReportedSeed;
  if (a.eval_seed < 0) a.eval_seed = 0;
  return a;
}

Plan MakePlan(const ExperimentArgs& a) {
  if (a.preset != "quick" && a.preset != "full" && a.preset != "paper")
    throw InputError("error: --preset " + a.preset + ": expected quick, full or paper");
  Plan plan;
  Preset& p = plan.p;
  p = ExperimentPreset(a.preset, a.env);
  if (!a.methods.empty()) p.methods = a.methods;
  if (a.seeds > 0) p.seeds = a.seeds;
  if (a.steps > 0) p.steps = a.steps;
  if (a.jobs < 1) throw InputError("error: --jobs must be at least 1");
  // Every input checked before anything is created on disk.
  std::vector<TaskEntry>& entries = plan.entries;
  // Names end up in scripts, YAML, logs and figures: a control character
  // in one is refused before anything is read or made.
  RefuseControlCharacters(a.out, "--out");
  for (const std::string& t : SplitList(a.tasks)) {
    RefuseControlCharacters(t, "--tasks");
    TaskEntry e = TaskOf(t);
    for (const TaskEntry& o : entries)
      if (o.key == e.key || o.path == e.path)
        throw InputError("error: --tasks: '" + t + "' is listed twice (as " + o.key + ")");
    plan.tasks.push_back(static_cast<int>(entries.size()));
    entries.push_back(e);
  }
  std::vector<std::string>& methods = plan.methods;
  methods = SplitList(p.methods);
  if (plan.tasks.empty() || methods.empty())
    throw InputError("error: --tasks and --methods must not be empty");
  for (size_t i = 0; i < methods.size(); ++i) {
    Method(methods[i]);
    for (size_t k = 0; k < i; ++k)
      if (methods[k] == methods[i])
        throw InputError("error: --methods: '" + methods[i] + "' is listed twice");
  }
  plan.out = fs::absolute(a.out).lexically_normal();
  plan.first_seed = static_cast<int>(a.first_seed);
  plan.eval_seed = static_cast<uint64_t>(a.eval_seed);
  plan.episodes = a.episodes;
  for (int t : plan.tasks)
    for (const std::string& m : methods)
      for (int seed = static_cast<int>(a.first_seed); seed < a.first_seed + p.seeds; ++seed) {
        RunSpec r;
        r.task = t;
        r.task_path = entries[static_cast<size_t>(t)].path;
        r.method = m;
        r.seed = seed;
        r.name = entries[static_cast<size_t>(t)].key + "-" + m + "-seed" + std::to_string(seed);
        r.dir = plan.out / "runs" / r.name;
        plan.runs.push_back(r);
      }
  return plan;
}

// --tasks as it would be given from anywhere: 1 and 2, or absolute paths.
std::string TasksOption(const Plan& plan) {
  std::string tasks;
  for (const TaskEntry& e : plan.entries)
    tasks += (tasks.empty() ? "" : ",") + (e.paper > 0 ? std::to_string(e.paper) : e.path);
  return tasks;
}

// Creates the experiment's directories (refusing one that holds runs unless
// resuming) and records its options for --resume.
void PrepareOut(const Plan& plan, const ExperimentArgs& a) {
  const fs::path& out = plan.out;
  RefuseLink(out.string());
  std::error_code exists_ec;
  // An experiment writes report.md, figures/ and videos/ at its top: a
  // directory of the user's that is not an experiment is never written into.
  if (fs::is_directory(out, exists_ec) && !fs::is_empty(out, exists_ec) &&
      !fs::exists(out / "experiment.yaml", exists_ec))
    throw InputError("error: --out " + base::Printable(a.out) +
                     " is a directory that holds other files and is not an agrl experiment (it "
                     "has no experiment.yaml); choose a new or empty directory");
  for (const char* d : {"runs", "figures", "videos", "slurm"}) RefuseLink((out / d).string());
  if (!a.resume && fs::exists(out / "runs") && !fs::is_empty(out / "runs"))
    throw InputError("error: " + base::Printable(a.out) +
                     " already holds runs: pass --resume to continue it, or choose a new --out");
  std::error_code ec;
  for (const char* d : {"runs", "figures", "videos"}) fs::create_directories(out / d, ec);
  if (ec || access(out.c_str(), W_OK) != 0)
    throw InputError("error: cannot create " + base::Printable(a.out) + ": " +
                     (ec ? ec.message() : std::string("not writable")));
  YAML::Emitter y;
  y << YAML::Comment("agrl experiment's options: --resume reads those it is not given");
  y << YAML::BeginMap;
  for (const auto& [key, value] : {std::pair<const char*, std::string>{"preset", a.preset},
                                   {"tasks", TasksOption(plan)},
                                   {"methods", plan.p.methods},
                                   {"env", plan.p.env}})
    y << YAML::Key << key << YAML::Value << value;
  y << YAML::Key << "seeds" << YAML::Value << plan.p.seeds;
  y << YAML::Key << "first_seed" << YAML::Value << a.first_seed;
  y << YAML::Key << "eval_seed" << YAML::Value << a.eval_seed;
  y << YAML::Key << "steps" << YAML::Value << a.steps;
  y << YAML::Key << "episodes" << YAML::Value << a.episodes << YAML::EndMap;
  WriteFileAtomic((out / "experiment.yaml").string(), std::string(y.c_str()) + "\n");
}

void Aggregate(const Plan& plan, const ExperimentArgs& a, std::chrono::steady_clock::time_point t0);

}  // namespace internal

void RunExperiment(const ExperimentArgs& args) {
  using namespace internal;
  ExperimentArgs a = WithRecordedOptions(args);
  if (a.launcher != "" && a.launcher != "local" && a.launcher != "slurm")
    throw InputError("error: --launcher " + a.launcher + ": expected local or slurm");
  if (!a.sbatch_args.empty() && a.launcher != "slurm")
    throw InputError("error: --sbatch-args needs --launcher slurm");
  if (a.dry_run && a.launcher != "slurm")
    throw InputError("error: --dry-run needs --launcher slurm");
  Plan plan = MakePlan(a);
  if (a.resume) CheckRecordedRuns(plan.runs, plan.entries, plan.p);
  const std::vector<Submission> subs = ReadSubmissions(plan);
  if (a.launcher.empty() && a.resume && !subs.empty() && !a.aggregate) {
    PrintStatus(plan, subs);
    return;
  }
  if (a.launcher == "slurm") {
    ParseSbatchArgs(a.sbatch_args);  // bad input refused before anything is written
    if (!a.dry_run) RequireSbatch();
    PrepareOut(plan, a);
    SubmitToSlurm(plan, a);
    return;
  }
  RequireGnuplot();
  if (!subs.empty() && !a.aggregate) {
    std::string queue_error;
    std::vector<RunState> states = RunStates(plan, subs, &queue_error);
    for (size_t i = 0; i < states.size(); ++i)
      if (states[i].active)
        throw InputError("error: " + plan.runs[i].name + " is " + states[i].state + " in Slurm (" +
                         states[i].detail +
                         "): wait for it, or scancel it, before running "
                         "the experiment here");
  }
  PrepareOut(plan, a);
  auto t0 = std::chrono::steady_clock::now();
  if (!a.aggregate) {
    media::InstallInterruptHandler();
    base::Out() << "agrl experiment --preset " << a.preset << ": " << plan.runs.size()
                << " runs on the " << plan.p.env << " world (" << plan.tasks.size() << " tasks x "
                << plan.methods.size() << " methods x " << plan.p.seeds << " seeds, "
                << (plan.p.steps > 0 ? std::to_string(plan.p.steps) : std::string("the default"))
                << " env steps each"
                << (plan.p.steps == 0 && plan.p.no_demo_steps > 0
                        ? ", " + std::to_string(plan.p.no_demo_steps) + " without demonstrations"
                        : std::string())
                << ", " << a.jobs << " at a time)\n";
    RunAll(plan.runs, plan.p, a);
  }
  Aggregate(plan, a, t0);
}

namespace internal {

// One (task, method)'s final evaluations pooled over its runs: the success
// rate with its Wilson interval over every trial, the steps to finish (a
// failure as the horizon) with a bootstrap interval, resampled within each
// run.
struct Pooled {
  int runs = 0;
  long long successes = 0, trials = 0;
  double success = 0, steps = 0;
  learn::Interval success_ci, steps_ci;
};

Pooled PoolRuns(const std::vector<RunResult>& rs, bool tuning = false) {
  Pooled p;
  std::vector<std::vector<double>> steps;
  for (const RunResult& r : rs) {
    const learn::EvalResult& e = tuning ? r.tuning : r.eval;
    steps.emplace_back();
    for (const learn::EpisodeOutcome& o : e.outcomes) {
      p.successes += o.success ? 1 : 0;
      steps.back().push_back(o.success ? o.steps : e.horizon);  // a failure as the horizon
    }
    p.trials += static_cast<long long>(e.outcomes.size());
    ++p.runs;
  }
  p.success = p.trials > 0 ? static_cast<double>(p.successes) / static_cast<double>(p.trials) : 0;
  p.success_ci = learn::WilsonInterval(p.successes, p.trials);
  p.steps = learn::MeanOfMeans(steps);
  p.steps_ci = learn::BootstrapMeanInterval(steps);
  return p;
}

// What the runs of an experiment gave, by (task, method): each finished
// run's evaluation, learning curve and seed, in the order of the runs.
struct Outcomes {
  std::map<std::pair<int, std::string>, std::vector<RunResult>> results;
  std::map<std::pair<int, std::string>, std::vector<Curve>> curves;
  std::map<std::pair<int, std::string>, std::vector<int>> seeds_of;
  std::vector<int> slot;                // each run's place in results (-1: it did not finish)
  std::vector<std::string> unfinished;  // "name: why"

  // r's place in results (-1: it did not finish); r is one of plan.runs.
  int Slot(const Plan& plan, const RunSpec& r) const {
    return slot[static_cast<size_t>(&r - plan.runs.data())];
  }
  bool finished(const Plan& plan, const RunSpec& r) const { return Slot(plan, r) >= 0; }
  const RunResult& Of(const Plan& plan, const RunSpec& r) const {
    return Results(r.task, r.method)[static_cast<size_t>(Slot(plan, r))];
  }
  template <typename T>
  static const std::vector<T>& Find(const std::map<std::pair<int, std::string>, std::vector<T>>& m,
                                    int task, const std::string& method) {
    static const std::vector<T> none;
    auto it = m.find({task, method});
    return it == m.end() ? none : it->second;
  }
  const std::vector<RunResult>& Results(int t, const std::string& m) const {
    return Find(results, t, m);
  }
  const std::vector<Curve>& Curves(int t, const std::string& m) const { return Find(curves, t, m); }
  const std::vector<int>& Seeds(int t, const std::string& m) const { return Find(seeds_of, t, m); }
  /// Results(t, m) pooled, on the held-out and on the tuning scenes: each
  /// (task, method) once (its bootstrap is the report's costliest step).
  /// Only for a (t, m) whose Results are not empty.
  std::map<std::pair<int, std::string>, Pooled> held_out, tuning;
  const Pooled& HeldOut(int t, const std::string& m) const { return held_out.at({t, m}); }
  const Pooled& Tuning(int t, const std::string& m) const { return tuning.at({t, m}); }
};

// Final policies: `episodes` seeded trials each from random configurations.
// Runs that did not finish (failed, stopped, never started) are left out
// and listed; InputError when none finished.
Outcomes EvaluateRuns(const Plan& plan) {
  const std::vector<RunSpec>& runs = plan.runs;
  base::Out() << "evaluating the final policies (" << plan.episodes << " held-out trials each, and "
              << kTuningTrials << " on the tuning scenes)\n";
  Outcomes o;
  o.slot.assign(runs.size(), -1);
  for (const RunSpec& r : runs) {
    if (!Finished(r) || !fs::exists(r.dir / "checkpoints" / "final.h5")) {
      std::string why = "did not finish";
      if (fs::exists(r.dir / "failed")) {
        why = "failed (" + FailureOf(r) + ")";
      } else if (!fs::exists(r.dir / "config.yaml")) {
        why = "never started";
      } else if (Resumable(r)) {
        why = "stopped at a checkpoint";
      }
      o.unfinished.push_back(r.name + ": " + why + "; log: runs/" + r.name + "/train.log");
      continue;
    }
    const auto key = std::make_pair(r.task, r.method);
    o.slot[static_cast<size_t>(&r - runs.data())] = static_cast<int>(o.results[key].size());
    o.results[key].push_back(EvaluateRun(r, plan.episodes, plan.eval_seed));
    o.curves[key].push_back(ReadProgress((r.dir / "progress.csv").string()));
    o.seeds_of[key].push_back(r.seed);
  }
  for (const auto& [key, rs] : o.results) {
    o.held_out[key] = PoolRuns(rs);
    o.tuning[key] = PoolRuns(rs, true);
  }
  if (runs.size() == o.unfinished.size())
    throw InputError("error: no run of " + base::Printable(plan.out.string()) +
                     " has finished:\n  " + o.unfinished[0] +
                     (o.unfinished.size() > 1
                          ? "\n  (and " + std::to_string(o.unfinished.size() - 1) + " more)"
                          : ""));
  return o;
}

// The learning curves and the success during training (the paper's Figure 5).
void PlotCurves(const Plan& plan, const Outcomes& o) {
  std::vector<Series> series;
  for (int t : plan.tasks)
    for (const std::string& m : plan.methods)
      if (!o.Curves(t, m).empty())
        series.push_back({plan.entries[t].label, Method(m).label, Pool(o.Curves(t, m))});
  PlotLearningCurves(plan.out / "figures" / "learning_curves", series);
  PlotLearningCurves(plan.out / "figures" / "success_curves", series, /*success=*/true);
}

// Figure 5's claim, measured: the env steps until a run's 10-trial
// evaluation first reaches 90 %, and from which it stays there. Writes
// figures/convergence.csv; returns the table in Markdown.
std::string ConvergenceTable(const Plan& plan, const Outcomes& o) {
  const std::vector<int>& tasks = plan.tasks;
  const std::vector<TaskEntry>& entries = plan.entries;
  const std::vector<std::string>& methods = plan.methods;
  std::ostringstream conv_md, conv_csv;
  conv_csv << "task,method,seed,first_90,holds_90\n";
  conv_md << "| Method |";
  std::string conv_rule = "|---|";
  for (int t : tasks) {
    conv_md << " " << entries[t].label << ": first at 90 % | " << entries[t].label
            << ": holds 90 % from |";
    conv_rule += "---:|---:|";
  }
  conv_md << "\n" << conv_rule << "\n";
  auto thousands = [](double steps) { return Fixed(steps / 1000.0, 0) + "k"; };
  for (const std::string& m : methods) {
    conv_md << "| " << Method(m).label << " |";
    for (int t : tasks) {
      std::vector<double> first, holds;
      const auto& cs = o.Curves(t, m);
      for (size_t k = 0; k < cs.size(); ++k) {
        const Curve& c = cs[k];
        double f = -1, h = -1;
        for (size_t i = 0; i < c.steps.size(); ++i)
          if (c.success[i] >= 0.9) {
            f = c.steps[i];
            break;
          }
        for (size_t i = c.steps.size(); i-- > 0 && c.success[i] >= 0.9;) h = c.steps[i];
        if (f >= 0) first.push_back(f);
        if (h >= 0) holds.push_back(h);
        conv_csv << entries[t].key << "," << m << "," << o.Seeds(t, m)[k] << ","
                 << (f >= 0 ? Fixed(f, 0) : "") << "," << (h >= 0 ? Fixed(h, 0) : "") << "\n";
      }
      auto cell = [&](const std::vector<double>& v) {
        const std::string of =
            " (" + std::to_string(v.size()) + "/" + std::to_string(cs.size()) + ")";
        if (v.empty()) return std::string("never") + of;
        double mean = 0;
        for (double x : v) mean += x;
        return thousands(mean / static_cast<double>(v.size())) + of;
      };
      conv_md << " " << cell(first) << " | " << cell(holds) << " |";
    }
    conv_md << "\n";
  }
  conv_md << "\nMean env steps over the seeds that got there (how many of them in brackets); "
             "\"holds\" is the first evaluation after which every evaluation is at 90 % or more.\n";
  WriteFileAtomic((plan.out / "figures" / "convergence.csv").string(), conv_csv.str());
  return conv_md.str();
}

// --- held-out figures with their intervals ----------------------------------

std::string SuccessCell(const Pooled& p) {
  return Fixed(100 * p.success, 0) + " % (" + Fixed(100 * p.success_ci.low, 0) + "-" +
         Fixed(100 * p.success_ci.high, 0) + ")";
}
std::string StepsCell(const Pooled& p) {
  return Fixed(p.steps) + " (" + Fixed(p.steps_ci.low) + "-" + Fixed(p.steps_ci.high) + ")";
}

// The held-out figures' provenance, for the report and the tables' notes.
std::string HeldOutText(const Plan& plan) {
  const int last = plan.first_seed + plan.p.seeds - 1;
  std::string seeds = plan.p.seeds == 1
                          ? "seed " + std::to_string(plan.first_seed)
                          : "seeds " + std::to_string(plan.first_seed) + "-" + std::to_string(last);
  return std::to_string(plan.episodes) + " held-out scenes per run (stream " +
         std::to_string(plan.eval_seed) + ", `agrl eval --eval-seed " +
         std::to_string(plan.eval_seed) + "`), training " + seeds;
}

// The success rate of the final policies per method and task (Figure 6),
// with their 95 % Wilson intervals as error bars.
void PlotSuccessRates(const Plan& plan, const Outcomes& o) {
  const std::vector<int>& tasks = plan.tasks;
  const std::vector<TaskEntry>& entries = plan.entries;
  const std::vector<std::string>& methods = plan.methods;
  std::ostringstream csv;
  csv << "method";
  for (int t : tasks)
    csv << "," << entries[t].key << "_success_rate," << entries[t].key << "_success_low,"
        << entries[t].key << "_success_high";
  csv << "\n";
  for (const std::string& m : methods) {
    csv << CsvField(Method(m).label);
    for (int t : tasks) {
      const auto& rs = o.Results(t, m);
      if (rs.empty()) {  // no run of it finished
        csv << ",NaN,NaN,NaN";
        continue;
      }
      const Pooled& p = o.HeldOut(t, m);
      csv << "," << p.success << "," << p.success_ci.low << "," << p.success_ci.high;
    }
    csv << "\n";
  }
  WriteFileAtomic((plan.out / "figures" / "success_rate.csv").string(), csv.str());
  std::ostringstream gp;
  gp << "set style data histogram\nset style histogram errorbars gap 1 lw 1\n"
     << "set style fill solid 0.8 border -1\nset yrange [0:1.05]\nset ylabel 'success rate "
        "(held out, 95 % CI)'\n"
     << "set grid ytics\nset key top right\nset xtics rotate by 20 right nomirror\nset bmargin "
        "7\nset rmargin 3\n";
  if (!o.unfinished.empty()) gp << "set datafile missing 'NaN'\n";
  gp << "plot ";
  const char* colors[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd"};
  for (size_t k = 0; k < tasks.size(); ++k) {
    if (k) gp << ", \\\n     ";
    gp << "'success_rate.csv' skip 1 using " << 2 + 3 * k << ":" << 3 + 3 * k << ":" << 4 + 3 * k
       << (k == 0 ? ":xtic(1)" : "") << " title " << GnuplotString(entries[tasks[k]].label)
       << " lc rgb '" << colors[k % 4] << "'";
  }
  gp << "\n";
  Gnuplot(plan.out / "figures" / "success_rate", gp.str(), "760,420");
}

// Steps to finish per method and task beside the paper's (Table 1), on the
// held-out scenes with their intervals: writes table_steps.{csv,md};
// returns the Markdown.
std::string StepsTable(const Plan& plan, const Outcomes& o) {
  const std::vector<int>& tasks = plan.tasks;
  const std::vector<TaskEntry>& entries = plan.entries;
  const std::vector<std::string>& methods = plan.methods;
  const Preset& p = plan.p;
  std::ostringstream md, csv;
  csv << "method";
  md << "| Method |";
  std::string rule = "|---|";
  for (int t : tasks) {
    const std::string& k = entries[t].key;
    const std::string& l = entries[t].label;
    csv << "," << k << "_steps," << k << "_steps_paper," << k << "_success_rate";
    md << " " << l << ": steps (ours) | " << l << ": steps (paper) | " << l << ": success |";
    rule += "---:|---:|---:|";
  }
  // The intervals after the columns of earlier versions, in the same order.
  for (int t : tasks) {
    const std::string& k = entries[t].key;
    csv << "," << k << "_steps_low," << k << "_steps_high," << k << "_success_low," << k
        << "_success_high";
  }
  csv << "\n";
  md << "\n" << rule << "\n";
  for (const std::string& m : methods) {
    const PaperRow& row = Method(m);
    csv << CsvField(row.label);
    md << "| " << row.label << " |";
    std::string intervals;
    for (int t : tasks) {
      const auto& rs = o.Results(t, m);
      // The paper's Table 1 has its two tasks only.
      const int pt = entries[t].paper;
      double paper = pt == 1 ? row.task1 : pt == 2 ? row.task2 : -1;
      const std::string seeds =
          rs.size() == static_cast<size_t>(p.seeds)
              ? ""
              : " (" + std::to_string(rs.size()) + "/" + std::to_string(p.seeds) + " seeds)";
      if (rs.empty()) {
        csv << ",,";
        if (paper >= 0) csv << paper;
        csv << ",";
        intervals += ",,,,";
        md << " — | " << (paper >= 0 ? Fixed(paper) : std::string("—")) << " | no run finished |";
        continue;
      }
      const Pooled& pool = o.HeldOut(t, m);
      csv << "," << pool.steps << ",";
      if (paper >= 0) csv << paper;
      csv << "," << pool.success;
      std::ostringstream iv;
      iv << "," << pool.steps_ci.low << "," << pool.steps_ci.high << "," << pool.success_ci.low
         << "," << pool.success_ci.high;
      intervals += iv.str();
      md << " " << StepsCell(pool) << seeds << " | "
         << (paper >= 0 ? Fixed(paper) : std::string("—")) << " | " << SuccessCell(pool) << " |";
    }
    csv << intervals << "\n";
    md << "\n";
  }
  md << "\nHeld out: " << HeldOutText(plan)
     << ". Steps to finish: the mean over the trials of each run and over runs, a failed trial "
        "counting as the horizon (100), as in the paper's Table 1; in brackets its 95 % "
        "bootstrap interval (10000 resamples, trials resampled within each run). Success: in "
        "brackets the 95 % Wilson interval over all the trials.\n";
  WriteFileAtomic((plan.out / "table_steps.csv").string(), csv.str());
  WriteFileAtomic((plan.out / "table_steps.md").string(), md.str());
  return md.str();
}

// The same final policies on the tuning scenes the presets were chosen on
// and on the held-out ones, side by side.
std::string InSampleTable(const Plan& plan, const Outcomes& o) {
  std::ostringstream md;
  md << "| Method |";
  std::string rule = "|---|";
  for (int t : plan.tasks) {
    md << " " << plan.entries[t].label << ": tuning scenes | " << plan.entries[t].label
       << ": held-out scenes |";
    rule += "---:|---:|";
  }
  md << "\n" << rule << "\n";
  for (const std::string& m : plan.methods) {
    md << "| " << Method(m).label << " |";
    for (int t : plan.tasks) {
      const auto& rs = o.Results(t, m);
      if (rs.empty()) {
        md << " — | — |";
        continue;
      }
      const Pooled &tuning = o.Tuning(t, m), &held = o.HeldOut(t, m);
      md << " " << SuccessCell(tuning) << ", " << StepsCell(tuning) << " steps | "
         << SuccessCell(held) << ", " << StepsCell(held) << " steps |";
    }
    md << "\n";
  }
  md << "\nTuning scenes: the " << kTuningTrials
     << " evaluation scenes the presets' values were chosen on (world seeds 700000-"
     << 700000 + kTuningTrials - 1 << ", `agrl eval --seed 0`); held-out scenes: " << plan.episodes
     << " per run from a stream no preset was chosen on. ";
  if (plan.first_seed < kFirstReportedSeed)
    md << "These runs' training seeds include some of the seeds 0-2 the presets were chosen on: "
          "their figures are in-sample in their seeds as well.\n";
  else
    md << "The training seeds (from " << plan.first_seed
       << ") are not the seeds 0-2 the presets were chosen on.\n";
  return md.str();
}

// Whether two pooled figures differ: only when their 95 % intervals do not
// overlap (a conservative test).
std::string Verdict(const learn::Interval& a, const learn::Interval& b, double va, double vb,
                    const char* more, const char* less) {
  if (a.Overlaps(b)) return "within noise";
  return std::string("differs (") + (va > vb ? more : less) + ")";
}

// Every method against the first (ours, as a rule), task by task: a
// difference only when the intervals say so.
std::string Comparisons(const Plan& plan, const Outcomes& o) {
  const std::string& base = plan.methods[0];
  std::ostringstream md;
  md << "| Task | " << Method(base).label << " against | success | steps |\n|---|---|---|---|\n";
  int rows = 0;
  for (int t : plan.tasks) {
    const auto& rb = o.Results(t, base);
    if (rb.empty()) continue;
    const Pooled& pb = o.HeldOut(t, base);
    for (size_t k = 1; k < plan.methods.size(); ++k) {
      const auto& rm = o.Results(t, plan.methods[k]);
      if (rm.empty()) continue;
      const Pooled& pm = o.HeldOut(t, plan.methods[k]);
      md << "| " << plan.entries[t].label << " | " << Method(plan.methods[k]).label << " | "
         << SuccessCell(pb) << " vs " << SuccessCell(pm) << ": "
         << Verdict(pb.success_ci, pm.success_ci, pb.success, pm.success, "higher", "lower")
         << " | " << StepsCell(pb) << " vs " << StepsCell(pm) << ": "
         << Verdict(pb.steps_ci, pm.steps_ci, pb.steps, pm.steps, "slower", "faster") << " |\n";
      ++rows;
    }
  }
  if (rows == 0) return "";
  md << "\nA difference is claimed only where the two 95 % intervals do not overlap.\n";
  return md.str();
}

// What the automaton reward buys and what the bonuses buy: ours, ours
// without bonuses, the shaped reward and the shaped reward plus (ours'
// bonuses and its sub-goals observed), with or without demonstrations,
// where the experiment ran all four.
std::string RewardAblation(const Plan& plan, const Outcomes& o) {
  struct Set {
    const char *name, *ours, *no_bonus, *shaped, *plus;
  } sets[] = {{"with demonstrations", "ours", "ours-no-bonus", "shaped-demo", "shaped-plus"},
              {"without demonstrations", "ours-no-demo", "ours-no-demo-no-bonus", "shaped-no-demo",
               "shaped-plus-no-demo"}};
  auto has = [&](const char* m) {
    return std::find(plan.methods.begin(), plan.methods.end(), m) != plan.methods.end();
  };
  std::ostringstream md;
  for (const Set& s : sets) {
    if (!has(s.ours) || !has(s.no_bonus) || !has(s.shaped) || !has(s.plus)) continue;
    md << "**" << s.name << "** (held out; success, steps):\n\n"
       << "| Task | reward | without bonuses | with ours' bonuses | what the bonuses buy |\n"
       << "|---|---|---:|---:|---|\n";
    std::string automaton_buys;
    for (int t : plan.tasks) {
      const auto &ro = o.Results(t, s.ours), &rn = o.Results(t, s.no_bonus),
                 &rs = o.Results(t, s.shaped), &rp = o.Results(t, s.plus);
      if (ro.empty() || rn.empty() || rs.empty() || rp.empty()) continue;
      const Pooled &po = o.HeldOut(t, s.ours), &pn = o.HeldOut(t, s.no_bonus),
                   &ps = o.HeldOut(t, s.shaped), &pp = o.HeldOut(t, s.plus);
      auto cell = [](const Pooled& p) { return SuccessCell(p) + ", " + StepsCell(p); };
      auto buys = [](const Pooled& with, const Pooled& without) {
        return "success " +
               Verdict(with.success_ci, without.success_ci, with.success, without.success, "higher",
                       "lower") +
               ", steps " +
               Verdict(with.steps_ci, without.steps_ci, with.steps, without.steps, "slower",
                       "faster");
      };
      const std::string& label = plan.entries[t].label;
      md << "| " << label << " | automaton (q observed) | " << cell(pn) << " | " << cell(po)
         << " | " << buys(po, pn) << " |\n"
         << "| " << label << " | shaped (plus: the sub-goals met observed) | " << cell(ps) << " | "
         << cell(pp) << " | " << buys(pp, ps) << " |\n";
      automaton_buys += "- " + label + ": ours against the shaped reward plus (the same bonuses " +
                        "and what is met observed): " + buys(po, pp) + "\n";
    }
    md << "\nWhat the automaton reward buys, the bonuses and what the policy observes being "
          "equal:\n\n"
       << automaton_buys << "\n";
  }
  return md.str();
}

// Videos: seed 0 (or the lowest that finished) of each (task, method); a
// filmstrip per task of its first method. Returns the videos' stems.
std::vector<std::string> RecordVideos(const Plan& plan, const Outcomes& o) {
  const std::vector<int>& tasks = plan.tasks;
  const std::vector<TaskEntry>& entries = plan.entries;
  const std::vector<std::string>& methods = plan.methods;
  const fs::path& out = plan.out;
  base::Out() << "recording the evaluation videos\n";
  std::vector<std::string> videos;
  for (int t : tasks)
    for (size_t k = 0; k < methods.size(); ++k) {
      const RunSpec* r = nullptr;
      for (const RunSpec& x : plan.runs)  // the lowest seed that finished
        if (x.task == t && x.method == methods[k] && o.finished(plan, x) &&
            (r == nullptr || x.seed < r->seed))
          r = &x;
      if (r == nullptr) continue;
      const std::string stem = entries[t].key + "-" + methods[k];
      fs::path video = out / "videos" / (stem + ".mp4");
      fs::path strip = out / "videos" / (entries[t].key + "_filmstrip.png");
      bool want_strip = k == 0 && !fs::exists(strip);
      // The first held-out scene, as the report's figures are held out.
      if (!fs::exists(video) || want_strip)
        EvaluateRunDir(r->dir.string(), 1, base::SeedFor(base::Stream::kHeldOut, plan.eval_seed),
                       "", fs::exists(video) ? "" : video.string(),
                       want_strip ? strip.string() : "");
      videos.push_back(stem);
    }

  return videos;
}

// The report's notes before its figures: the runs that did not finish, runs
// cut short, and what the shaped-reward baseline is given.
std::string ReportNotes(const Plan& plan, const Outcomes& o) {
  const std::vector<std::string>& methods = plan.methods;
  const Preset& p = plan.p;
  std::ostringstream text;
  if (!o.unfinished.empty()) {
    text << "**" << o.unfinished.size() << " of the " << plan.runs.size()
         << " runs did not finish**; everything below covers the others:\n\n";
    for (const std::string& u : o.unfinished) text << "- " << u << "\n";
    text << "\n";
  }
  if (p.steps == 0 && p.no_demo_steps > 0) {
    bool cut = false;
    for (const std::string& m : methods) cut = cut || !Method(m).demos;
    if (cut)
      text << "**The runs without demonstrations are cut short:** " << p.no_demo_steps
           << " env steps, against their preset's budget (`agrl train --show-preset "
           << p.train_preset
           << "`), so that this preset stays within a quarter of an hour: the first "
           << p.no_demo_steps
           << " steps of their whole runs, with those runs' learning-rate and replay schedules "
              "(`agrl train --end-after`). They are not expected to converge in it; `agrl "
              "experiment --preset full` gives them their whole budget.\n\n";
  }
  {
    bool shaped = false, plus = false;
    for (const std::string& m : methods) {
      shaped = shaped || std::string(Method(m).reward) == "shaped";
      plus = plus || std::string(Method(m).reward) == "shaped-plus";
    }
    if (shaped)
      text << "The shaped-reward baseline, as the paper gives it, gets its run's preset's "
              "exploration, warm-up, observation normalisation, n-step returns, table penalty "
              "and budget, but not ours' success and progress bonuses, and it does not observe "
              "which sub-goals it has met (ours observes its automaton state); it has no "
              "counterfactual experience, which needs an automaton state."
           << (plus ? "" : " `--methods shaped-plus` gives it both.") << "\n\n";
    if (plus)
      text << "The shaped reward plus (`shaped-plus`) is that baseline with ours' success and "
              "progress bonuses (a bonus for each region reached) and the regions it has reached "
              "in its observation (one 0/1 each): all ours has but the automaton's reward and "
              "counterfactual experience.\n\n";
  }
  return text.str();
}

// report.md: what was run, the notes, the figures and tables, every run,
// the videos and one run's configuration.
void WriteReport(const Plan& plan, const ExperimentArgs& a, const Outcomes& o,
                 const std::string& convergence, const std::string& steps,
                 const std::vector<std::string>& videos, double wall) {
  const std::vector<int>& tasks = plan.tasks;
  const std::vector<TaskEntry>& entries = plan.entries;
  const Preset& p = plan.p;
  std::ostringstream rep;
  rep << "# agrl experiment: the paper's comparison\n\n"
      << "Preset `" << a.preset << "` on the " << p.env << " world: tasks " << a.tasks
      << ", methods " << p.methods << ", " << p.seeds << " seed(s) per method, "
      << (p.steps > 0 ? std::to_string(p.steps) : std::string("agrl train's default number of"))
      << " env steps per run (train preset `" << p.train_preset
      << "`). Wall time of this invocation: " << static_cast<int>(wall) << " s.\n\n";
  rep << "**Held out.** The final policies' figures (Figure 6, Table 1, the comparisons and the "
         "runs' table) are on "
      << HeldOutText(plan)
      << ". The learning curves and the convergence table come from the 10-trial evaluations "
         "during training, on the training seeds' own evaluation scenes: those are not held "
         "out. The presets were chosen on training seeds 0-2 and the tuning scenes (world seeds "
         "700000-"
      << 700000 + kTuningTrials - 1 << "); a table below gives both.\n\n";
  rep << ReportNotes(plan, o);
  rep << "## Learning curves (the paper's Figure 5)\n\n![learning "
         "curves](figures/learning_curves.png)\n\n"
      << "Robustness of the task formula over "
      << "evaluation trajectories from q0, mean and standard deviation "
      << "pooled over seeds.\n\n## Convergence: demonstrations and counterfactual experience\n\n"
      << "![success during training](figures/success_curves.png)\n\n"
      << convergence << "\n## Success rate of the final policies (Figure 6)\n\n"
      << "![success rate](figures/success_rate.png)\n\n## Steps to finish (Table 1)\n\n"
      << steps;
  const std::string comparisons = Comparisons(plan, o);
  if (!comparisons.empty()) rep << "\n## Differences: what the intervals say\n\n" << comparisons;
  const std::string ablation = RewardAblation(plan, o);
  if (!ablation.empty())
    rep << "\n## What the automaton reward buys, and what the bonuses buy\n\n" << ablation;
  rep << "\n## In-sample and held out\n\n" << InSampleTable(plan, o);
  rep << "\n## Runs\n\nHeld-out scenes, and in the last columns the tuning scenes.\n\n| Run | "
         "success | steps (successes) | robustness | wall time | tuning: success | tuning: steps "
         "(successes) |\n|---|---:|---:|---:|---:|---:|---:|\n";
  for (const RunSpec& r : plan.runs) {
    if (!o.finished(plan, r)) {
      rep << "| " << r.name << " | did not finish | — | — | — | — | — |\n";
      continue;
    }
    const RunResult& res = o.Of(plan, r);
    rep << "| " << r.name << " | " << Fixed(100 * res.eval.success_rate, 0) << " % | "
        << Fixed(res.eval.steps_to_finish_mean) << " | " << Fixed(res.eval.robustness_mean, 3)
        << " ± " << Fixed(res.eval.robustness_std, 3) << " | " << static_cast<int>(res.wall_seconds)
        << " s | " << Fixed(100 * res.tuning.success_rate, 0) << " % | "
        << Fixed(res.tuning.steps_to_finish_mean) << " |\n";
  }
  rep << "\n## Videos\n\n";
  for (const std::string& v : videos) rep << "- [" << v << "](videos/" << v << ".mp4)\n";
  for (int t : tasks)
    if (fs::exists(plan.out / "videos" / (entries[t].key + "_filmstrip.png")))
      rep << "\n![" << entries[t].label << " filmstrip](videos/" << entries[t].key
          << "_filmstrip.png)\n";
  const RunSpec* first = &plan.runs[0];
  for (const RunSpec& r : plan.runs)
    if (o.finished(plan, r)) {
      first = &r;
      break;
    }
  rep << "\n## Configuration\n\nEach run's resolved configuration is `runs/<run>/config.yaml`; "
      << first->name << "'s:\n\n```yaml\n"
      << ReadFile((first->dir / "config.yaml").string()) << "```\n";
  WriteFileAtomic((plan.out / "report.md").string(), rep.str());
}

void Aggregate(const Plan& plan, const ExperimentArgs& a,
               std::chrono::steady_clock::time_point t0) {
  const Outcomes o = EvaluateRuns(plan);
  PlotCurves(plan, o);
  const std::string convergence = ConvergenceTable(plan, o);
  PlotSuccessRates(plan, o);
  const std::string steps = StepsTable(plan, o);
  const std::vector<std::string> videos = RecordVideos(plan, o);
  WriteReport(plan, a, o, convergence, steps, videos,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  const fs::path& out = plan.out;
  base::Out() << "\nwrote " << (out / "report.md").string() << "\n      "
              << (out / "figures").string()
              << "/{learning_curves,success_rate}.{png,svg,csv,gp}\n      "
              << (out / "table_steps.md").string() << ", table_steps.csv\n      "
              << (out / "videos").string() << "/ (" << videos.size()
              << " evaluation videos, filmstrips)\n\n"
              << steps;
  if (!o.unfinished.empty()) {
    std::string list;
    for (const std::string& u : o.unfinished) list += "\n  " + u;
    throw InputError("error: " + std::to_string(o.unfinished.size()) + " of the " +
                     std::to_string(plan.runs.size()) +
                     " runs did not finish; the report covers the others:" + list);
  }
}

}  // namespace internal

// --- agrl plot -------------------------------------------------------------

void RunPlot(const std::vector<std::string>& run_dirs, const std::string& out) {
  using namespace internal;
  RequireGnuplot();
  fs::path o(out);
  if (o.extension() != ".png" && o.extension() != ".svg")
    throw InputError("error: --out " + base::Printable(out) + ": expected a .png or .svg file");
  RefuseControlCharacters(out, "--out");
  CheckWritable(out);
  std::map<std::pair<std::string, std::string>, std::vector<Curve>> groups;
  std::vector<std::pair<std::string, std::string>> order;
  for (const std::string& d : run_dirs) {
    YAML::Node cfg;
    try {
      cfg = ReadYaml((fs::path(d) / "config.yaml").string());
    } catch (const InputError& e) {
      throw InputError("error: " + base::Printable(d) +
                           " is not a run directory (no readable config.yaml: " + e.what() + ")",
                       e.os_error());
    }
    std::string task = fs::path(cfg["task"].as<std::string>()).stem().string();
    bool demos = cfg["demo_transitions"] && cfg["demo_transitions"].as<long long>() > 0;
    const std::string reward = cfg["reward"].as<std::string>();
    std::string method =
        Method(reward == "shaped"        ? (demos ? "shaped-demo" : "shaped-no-demo")
               : reward == "shaped-plus" ? (demos ? "shaped-plus" : "shaped-plus-no-demo")
                                         : (demos ? "ours" : "ours-no-demo"))
            .label;
    auto key = std::make_pair(task, method);
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(ReadProgress((fs::path(d) / "progress.csv").string()));
  }
  std::vector<Series> series;
  for (const auto& k : order) series.push_back({k.first, k.second, Pool(groups[k])});
  fs::path stem = o.parent_path() / o.stem();
  if (stem.parent_path().empty()) stem = fs::path(".") / stem;
  PlotLearningCurves(stem, series);
  base::Out() << "wrote " << stem.string() << ".{png,svg,csv,gp}\n";
}

}  // namespace agrl::experiment
