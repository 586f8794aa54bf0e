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
#include "app/task/task.h"
#include "app/task/worlds.h"
#include "base/atomic_file.h"
#include "base/printable.h"
#include "base/report.h"
#include "fsa/export.h"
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
    {"ours-crm", "Ours with CRM", -1, -1, "fsa", true, 1},
    {"ours-no-crm", "Ours without CRM", -1, -1, "fsa", true, 0},
    {"ours-no-demo-no-crm", "Ours without demonstration or CRM", -1, -1, "fsa", false, 0},
};
const PaperRow& Method(const std::string& name) {
  for (const PaperRow& m : kMethods)
    if (name == m.method) return m;
  throw InputError("error: --methods: unknown method '" + name +
                   "' (expected ours, ours-no-demo, shaped-demo, shaped-no-demo, ours-crm, "
                   "ours-no-crm or ours-no-demo-no-crm)");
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
    const std::string methods = std::string("ours,ours-no-demo,shaped-demo,shaped-no-demo,") +
                                (crm ? "ours-no-crm" : "ours-crm") + ",ours-no-demo-no-crm";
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
  return m.crm >= 0 ? run_dir / "method.yaml" : fs::path();
}
void WriteMethodConfig(const fs::path& run_dir, const PaperRow& m) {
  const fs::path path = MethodConfig(run_dir, m);
  if (!path.empty()) WriteFileAtomic(path.string(), m.crm ? "crm: true\n" : "crm: false\n");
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
    RunRequest q;
    q.preset = p.train_preset;
    q.demos = m.demos;
    q.shaped = std::string(m.reward) == "shaped";
    q.steps = RunSteps(p);
    q.end_after = RunEndAfter(p, m);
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
  learn::EvalResult eval;
  double wall_seconds = 0,
         steps_all = 0;  ///< steps_all: failures count as the horizon (the paper's Table 1)
};

RunResult EvaluateRun(const RunSpec& r, int episodes) {
  const fs::path cache = r.dir / "final_eval.yaml";
  RunResult out;
  YAML::Node done = ReadYaml((r.dir / "done").string());
  out.wall_seconds = done["wall_seconds"] ? done["wall_seconds"].as<double>() : 0;
  if (fs::exists(cache)) {
    YAML::Node y = ReadYaml(cache.string());
    if (y["episodes"] && y["episodes"].as<int>() == episodes) {
      out.eval.episodes = episodes;
      out.eval.success_rate = y["success_rate"].as<double>();
      out.eval.steps_to_finish_mean = y["steps_to_finish_mean"].as<double>();
      out.eval.robustness_mean = y["robustness_mean"].as<double>();
      out.eval.robustness_std = y["robustness_std"].as<double>();
      out.eval.steps_all_mean = y["steps_all_mean"].as<double>();
      return out;
    }
  }
  out.eval = EvaluateRunDir(r.dir.string(), episodes, 0);
  YAML::Emitter y;  // numbers that read back bit for bit: a resumed report is the same
  y.SetDoublePrecision(17);
  y << YAML::BeginMap << YAML::Key << "episodes" << YAML::Value << episodes;
  for (const auto& [key, value] : {std::pair{"success_rate", out.eval.success_rate},
                                   {"steps_to_finish_mean", out.eval.steps_to_finish_mean},
                                   {"steps_all_mean", out.eval.steps_all_mean},
                                   {"robustness_mean", out.eval.robustness_mean},
                                   {"robustness_std", out.eval.robustness_std}})
    y << YAML::Key << key << YAML::Value << value;
  y << YAML::EndMap;
  WriteFileAtomic(cache.string(), std::string(y.c_str()) + "\n");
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
    } catch (const YAML::Exception& e) {
      throw InputError(file.string() + ":" + std::to_string(e.mark.line + 1) + ":" +
                       std::to_string(e.mark.column + 1) + ": error: " + e.msg +
                       " (the options this experiment was made with; pass them on the command "
                       "line instead)");
    }
  }
  if (a.preset.empty()) a.preset = "quick";
  if (a.tasks.empty()) a.tasks = "1,2";
  if (a.episodes == 0) a.episodes = 50;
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
  for (int t : plan.tasks)
    for (const std::string& m : methods)
      for (int seed = 0; seed < p.seeds; ++seed) {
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
};

// Final policies: `episodes` seeded trials each from random configurations.
// Runs that did not finish (failed, stopped, never started) are left out
// and listed; InputError when none finished.
Outcomes EvaluateRuns(const Plan& plan, int episodes) {
  const std::vector<RunSpec>& runs = plan.runs;
  base::Out() << "evaluating the final policies (" << episodes << " trials each)\n";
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
    o.results[key].push_back(EvaluateRun(r, episodes));
    o.curves[key].push_back(ReadProgress((r.dir / "progress.csv").string()));
    o.seeds_of[key].push_back(r.seed);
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

// The success rate of the final policies per method and task (Figure 6).
void PlotSuccessRates(const Plan& plan, const Outcomes& o) {
  const std::vector<int>& tasks = plan.tasks;
  const std::vector<TaskEntry>& entries = plan.entries;
  const std::vector<std::string>& methods = plan.methods;
  std::ostringstream csv;
  csv << "method";
  for (int t : tasks)
    csv << "," << entries[t].key << "_success_rate," << entries[t].key << "_success_std";
  csv << "\n";
  for (const std::string& m : methods) {
    csv << Method(m).label;
    for (int t : tasks) {
      const auto& rs = o.Results(t, m);
      if (rs.empty()) {  // no run of it finished
        csv << ",NaN,NaN";
        continue;
      }
      double mean = 0, sq = 0;
      for (const auto& r : rs)
        mean += r.eval.success_rate, sq += r.eval.success_rate * r.eval.success_rate;
      mean /= rs.size();
      csv << "," << mean << "," << std::sqrt(std::max(0.0, sq / rs.size() - mean * mean));
    }
    csv << "\n";
  }
  WriteFileAtomic((plan.out / "figures" / "success_rate.csv").string(), csv.str());
  std::ostringstream gp;
  gp << "set style data histogram\nset style histogram errorbars gap 1 lw 1\n"
     << "set style fill solid 0.8 border -1\nset yrange [0:1.05]\nset ylabel 'success rate "
        "(final policy)'\n"
     << "set grid ytics\nset key top right\nset xtics rotate by 20 right nomirror\nset bmargin "
        "7\nset rmargin 3\n";
  if (!o.unfinished.empty()) gp << "set datafile missing 'NaN'\n";
  gp << "plot ";
  const char* colors[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd"};
  for (size_t k = 0; k < tasks.size(); ++k) {
    if (k) gp << ", \\\n     ";
    gp << "'success_rate.csv' skip 1 using " << 2 + 2 * k << ":" << 3 + 2 * k
       << (k == 0 ? ":xtic(1)" : "") << " title " << GnuplotString(entries[tasks[k]].label)
       << " lc rgb '" << colors[k % 4] << "'";
  }
  gp << "\n";
  Gnuplot(plan.out / "figures" / "success_rate", gp.str(), "760,420");
}

// Steps to finish per method and task beside the paper's (Table 1): writes
// table_steps.{csv,md}; returns the Markdown.
std::string StepsTable(const Plan& plan, const Outcomes& o, int episodes) {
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
  csv << "\n";
  md << "\n" << rule << "\n";
  for (const std::string& m : methods) {
    const PaperRow& row = Method(m);
    csv << row.label;
    md << "| " << row.label << " |";
    for (int t : tasks) {
      const auto& rs = o.Results(t, m);
      double steps = 0, succ = 0;
      for (const auto& r : rs) steps += r.eval.steps_all_mean, succ += r.eval.success_rate;
      steps /= rs.size();
      succ /= rs.size();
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
        md << " — | " << (paper >= 0 ? Fixed(paper) : std::string("—")) << " | no run finished |";
        continue;
      }
      csv << "," << steps << ",";
      if (paper >= 0) csv << paper;
      csv << "," << succ;
      md << " " << Fixed(steps) << seeds << " | " << (paper >= 0 ? Fixed(paper) : std::string("—"))
         << " | " << Fixed(100 * succ, 0) << " % |";
    }
    csv << "\n";
    md << "\n";
  }
  md << "\nSteps to finish: the mean over " << episodes
     << " trials per run and over seeds, a failed trial counting as the horizon (100), as in the "
        "paper's Table 1.\n";
  WriteFileAtomic((plan.out / "table_steps.csv").string(), csv.str());
  WriteFileAtomic((plan.out / "table_steps.md").string(), md.str());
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
      if (!fs::exists(video) || want_strip)
        EvaluateRunDir(r->dir.string(), 1, 0, "", fs::exists(video) ? "" : video.string(),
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
    bool shaped = false;
    for (const std::string& m : methods)
      shaped = shaped || std::string(Method(m).reward) == "shaped";
    if (shaped)
      text
          << "The shaped-reward baseline gets everything its run's preset gives ours (exploration, "
             "warm-up, observation normalisation, n-step returns, the table penalty, the budget) "
             "except counterfactual experience, which needs an automaton state; each run's "
             "`config.yaml` lists what it had.\n\n";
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
  rep << ReportNotes(plan, o);
  rep << "## Learning curves (the paper's Figure 5)\n\n![learning "
         "curves](figures/learning_curves.png)\n\n"
      << "Robustness of the task formula over "
      << "evaluation trajectories from q0, mean and standard deviation "
      << "pooled over seeds.\n\n## Convergence: demonstrations and counterfactual experience\n\n"
      << "![success during training](figures/success_curves.png)\n\n"
      << convergence << "\n## Success rate of the final policies (Figure 6)\n\n"
      << "![success rate](figures/success_rate.png)\n\n## Steps to finish (Table 1)\n\n"
      << steps
      << "\n## Runs\n\n| Run | success | steps (successes) | robustness | wall time "
         "|\n|---|---:|---:|---:|---:|\n";
  for (const RunSpec& r : plan.runs) {
    if (!o.finished(plan, r)) {
      rep << "| " << r.name << " | did not finish | — | — | — |\n";
      continue;
    }
    const RunResult& res = o.Of(plan, r);
    rep << "| " << r.name << " | " << Fixed(100 * res.eval.success_rate, 0) << " % | "
        << Fixed(res.eval.steps_to_finish_mean) << " | " << Fixed(res.eval.robustness_mean, 3)
        << " ± " << Fixed(res.eval.robustness_std, 3) << " | " << static_cast<int>(res.wall_seconds)
        << " s |\n";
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
  const Outcomes o = EvaluateRuns(plan, a.episodes);
  PlotCurves(plan, o);
  const std::string convergence = ConvergenceTable(plan, o);
  PlotSuccessRates(plan, o);
  const std::string steps = StepsTable(plan, o, a.episodes);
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
    std::string method =
        cfg["reward"].as<std::string>() == "shaped"
            ? (demos ? "Shaped reward with demonstration" : "Shaped reward without demonstration")
            : (demos ? "Ours" : "Ours without demonstration");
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
