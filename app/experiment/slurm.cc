// The Slurm launcher: scripts, sbatch and squeue. See slurm.h.

#include "app/experiment/slurm.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string_view>

#include "app/experiment/process.h"
#include "app/task/io.h"
#include "base/printable.h"

namespace agrl::experiment {

using task::InputError;

namespace {

// A word for bash: as it is when it is plain, else in single quotes.
std::string ShellWord(const std::string& s) {
  bool plain = !s.empty();
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) ||
          std::string("/._-+=:,@%").find(c) != std::string::npos))
      plain = false;
  if (plain) return s;
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

std::string ShellLine(const std::vector<std::string>& words) {
  std::string o;
  for (const std::string& w : words) o += (o.empty() ? "" : " ") + ShellWord(w);
  return o;
}

// Runs `words` (no shell: an argument vector) with stdout and stderr
// captured together; the exit status, -1 when it did not start or was
// killed (`output` then says how).
int Capture(const std::vector<std::string>& words, std::string* output) {
  ProcessSpec spec;
  spec.argv = words;
  spec.capture = true;
  const ProcessResult r = RunProcess(spec, output);
  if (!r.started || r.signal != 0) {
    *output += (output->empty() ? "" : "\n") + r.error;
    return -1;
  }
  return r.exit_code;
}

std::string Trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t\r\n"), e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// An array spec of sorted indices: 0-3,7,9-10.
std::string ArraySpec(const std::vector<int>& indices) {
  std::string o;
  for (size_t i = 0; i < indices.size();) {
    size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    o += (o.empty() ? "" : ",") + std::to_string(indices[i]);
    if (j > i) o += "-" + std::to_string(indices[j]);
    i = j + 1;
  }
  return o;
}

std::string Header(const std::string& name, double minutes, const std::string& log,
                   const SlurmJob& job) {
  std::ostringstream o;
  o << "#SBATCH --job-name=" << name
    << "\n#SBATCH --cpus-per-task=1\n#SBATCH --time=" << SlurmTime(minutes)
    << "\n#SBATCH --open-mode=append\n#SBATCH --output="
    << ShellWord(job.out + "/slurm/logs/" + log) << "\n";
  return o.str();
}

std::string UserLines(const SlurmJob& job) {
  if (job.sbatch_lines.empty()) return "";
  std::string o = "# --sbatch-args (after agrl's defaults, so they win)\n";
  for (const std::string& l : job.sbatch_lines) o += "#SBATCH " + l + "\n";
  return o;
}

// sbatch's long options (Slurm 22.05), for resolving an abbreviation the
// way sbatch's getopt_long does: an exact name, or a prefix of exactly one.
constexpr std::string_view kSbatchLong =
    "account acctg-freq array batch bb bbf begin chdir cluster-constraint clusters comment "
    "constraint container contiguous core-spec cores-per-socket cpu-freq cpus-per-gpu "
    "cpus-per-task deadline delay-boot dependency distribution error exclude exclusive "
    "export export-file extra-node-info get-user-env gid gpu-bind gpu-freq gpus "
    "gpus-per-node gpus-per-socket gpus-per-task gres gres-flags help hint hold ignore-pbs "
    "input job-name kill-on-invalid-dep licenses mail-type mail-user mcs-label mem mem-bind "
    "mem-per-cpu mem-per-gpu mincpus network nice no-kill no-requeue nodefile nodelist nodes "
    "ntasks ntasks-per-core ntasks-per-gpu ntasks-per-node ntasks-per-socket open-mode "
    "output overcommit oversubscribe parsable partition power prefer priority profile "
    "propagate qos quiet reboot requeue reservation signal sockets-per-node spread-job "
    "switches test-only thread-spec threads-per-core time time-min tmp uid usage "
    "use-min-nodes verbose version wait wait-all-nodes wckey wrap ";
// Its short options that take a value (attached, -a0-3, or the next word),
// and those that take none (and may be grouped, -Qv).
constexpr const char* kSbatchShortWithValue = "ABbcCdDeFGiJLmMnNopqStwx";
constexpr const char* kSbatchShortFlags = "hHkOQsuvVW";
// What agrl's scripts set themselves, and why a user may not.
struct Reserved {
  const char* name;
  char short_name;
};
constexpr Reserved kReserved[] = {{"array", 'a'},   {"dependency", 'd'}, {"output", 'o'},
                                  {"open-mode", 0}, {"requeue", 0},      {"no-requeue", 0},
                                  {"signal", 0},    {"wrap", 0},         {"parsable", 0}};

[[noreturn]] void ReservedOption(const std::string& word, const std::string& as) {
  throw InputError("error: --sbatch-args: '" + base::Printable(word) + "' is sbatch's --" + as +
                   ", which is agrl's to set (the runs' array, the aggregate's dependency, the "
                   "logs under the experiment's slurm/logs, the signal before the time limit "
                   "and requeueing)");
}

// The long option `name` (without --) as sbatch resolves it: itself, the
// one option it abbreviates, or "" for an option this list does not know
// (passed on for sbatch to judge). InputError when it is ambiguous.
std::string ResolveLong(const std::string& word, const std::string& name) {
  std::vector<std::string> matches;
  std::istringstream all{std::string(kSbatchLong)};
  for (std::string o; all >> o;) {
    if (name == o) return o;
    if (o.compare(0, name.size(), name) == 0) matches.push_back(o);
  }
  if (matches.size() == 1) return matches[0];
  if (matches.size() > 1) {
    std::string list;
    for (const std::string& m : matches) list += (list.empty() ? "--" : ", --") + m;
    throw InputError("error: --sbatch-args: '" + base::Printable(word) +
                     "' is ambiguous: sbatch reads it as any of " + list +
                     "; write the option's whole name");
  }
  return "";
}

}  // namespace

std::vector<std::string> ParseSbatchArgs(const std::string& args) {
  for (char c : args)
    if (c == '"' || c == '\'' || c == '\\' || c == '`' || c == '$' || c == ';' ||
        base::HasControl(std::string_view(&c, 1)))
      throw InputError(
          "error: --sbatch-args \"" + base::Printable(args) + "\": '" +
          base::Printable(std::string(1, c)) +
          "' is not allowed: the options become #SBATCH lines, which sbatch splits at spaces "
          "without a shell; give each option as --name=value without quotes, e.g. "
          "--sbatch-args \"--partition=long --time=4:00:00 --account=proj\"");
  std::vector<std::string> lines;
  std::istringstream in(args);
  std::string w;
  while (in >> w) {
    if (w[0] == '-') {
      lines.push_back(w);
    } else if (lines.empty()) {
      throw InputError("error: --sbatch-args \"" + base::Printable(args) + "\": '" +
                       base::Printable(w) +
                       "' comes before any option; expected options of sbatch, e.g. "
                       "--partition=long");
    } else {
      lines.back() += " " + w;
    }
  }
  for (const std::string& l : lines) {
    const std::string word = l.substr(0, l.find(' '));
    if (word.size() > 2 && word[1] == '-') {
      const std::string name = word.substr(2, word.find('=') - 2);
      const std::string resolved = ResolveLong(word, name);
      for (const Reserved& r : kReserved)
        if (resolved == r.name) ReservedOption(word, r.name);
      continue;
    }
    if (word == "-" || word == "--") continue;  // sbatch's own error
    // A group of short options: flags, then at most one that takes a value
    // (the rest of the word, or the next one).
    for (size_t i = 1; i < word.size(); ++i) {
      const char c = word[i];
      for (const Reserved& r : kReserved)
        if (r.short_name != 0 && c == r.short_name) ReservedOption(word, r.name);
      if (std::strchr(kSbatchShortWithValue, c) != nullptr) break;
      if (std::strchr(kSbatchShortFlags, c) == nullptr) break;  // unknown: sbatch judges it
    }
  }
  return lines;
}

std::string SlurmTime(double minutes) {
  long long m = static_cast<long long>(std::ceil(std::max(1.0, minutes)));
  char b[32];
  std::snprintf(b, sizeof b, "%lld-%02lld:%02lld:00", m / 1440, m / 60 % 24, m % 60);
  return b;
}

std::string RunsScript(const SlurmJob& job, const std::vector<int>& indices) {
  double minutes = 0;
  for (int i : indices) minutes = std::max(minutes, job.runs[static_cast<size_t>(i)].minutes);
  std::ostringstream o;
  o << "#!/bin/bash\n"
       "# agrl experiment --launcher slurm: the training runs, one per array index.\n"
       "# Each task runs `agrl train` into its run directory and resumes from its\n"
       "# checkpoint when it has one. SIGUSR1 (sent before the time limit) and\n"
       "# SIGTERM (preemption, `scancel --batch --signal=TERM`) are passed to agrl,\n"
       "# which checkpoints and stops; the task then requeues itself, and the next\n"
       "# attempt resumes bit for bit. A run that fails leaves DIR/failed and the\n"
       "# task ends with status 0, so that the aggregate (afterok on this array)\n"
       "# still runs and reports it.\n"
    << Header("agrl-runs", minutes, "runs-%A_%a.out", job)
    << "#SBATCH --array=" << ArraySpec(indices) << "\n#SBATCH --requeue\n#SBATCH --signal=B:USR1@"
    << job.signal_seconds << "\n"
    << UserLines(job)
    << "set -u\n"
       "AGRL="
    << ShellWord(job.agrl)
    << "\n"
       "task=\"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"\n"
       "\n"
       "stop_signal=\n"
       "child=\n"
       "forward() {\n"
       "  stop_signal=$1\n"
       "  if [ -n \"$child\" ]; then kill -s \"$1\" \"$child\" 2>/dev/null; fi\n"
       "}\n"
       "trap 'forward TERM' TERM\n"
       "trap 'forward USR1' USR1\n"
       "\n"
       "# run DIR ARGS...: agrl train ARGS into DIR; records DIR/done or DIR/failed.\n"
       "run() {\n"
       "  local dir=$1 rc start=$SECONDS\n"
       "  shift\n"
       "  local resume=()\n"
       "  if [ -f \"$dir/checkpoints/last.h5\" ]; then\n"
       "    resume=(--resume)\n"
       "  elif [ -d \"$dir\" ]; then  # begun but never checkpointed: start again\n"
       "    find \"$dir\" -mindepth 1 -maxdepth 1 ! -name method.yaml -exec rm -rf {} +\n"
       "  fi\n"
       "  mkdir -p \"$dir\" && rm -f \"$dir/failed\"\n"
       "  echo \"agrl-runs $task on $(hostname), attempt $((${SLURM_RESTART_COUNT:-0} + 1)): "
       "$dir ${resume[*]}\"\n"
       "  \"$AGRL\" train \"$@\" --out \"$dir\" \"${resume[@]}\" >> \"$dir/train.log\" 2>&1 &\n"
       "  child=$!\n"
       "  while :; do  # a trapped signal ends wait early; wait again for agrl\n"
       "    wait \"$child\"\n"
       "    rc=$?\n"
       "    kill -0 \"$child\" 2>/dev/null || break\n"
       "  done\n"
       "  child=\n"
       "  if [ \"$rc\" -eq 0 ]; then\n"
       "    printf 'wall_seconds: %s\\n' $((SECONDS - start)) > \"$dir/done.tmp\" &&\n"
       "      mv \"$dir/done.tmp\" \"$dir/done\"\n"
       "    echo \"agrl-runs $task: done\"\n"
       "  elif [ -n \"$stop_signal\" ] && [ -f \"$dir/checkpoints/last.h5\" ]; then\n"
       "    echo \"agrl-runs $task: stopped by SIG$stop_signal at a checkpoint; requeueing\"\n"
       "    scontrol requeue \"$task\" || exit 1\n"
       "  else\n"
       "    printf 'exit_code: %s\\njob: %s\\nnode: %s\\n' \"$rc\" \"$task\" \"$(hostname)\" \\\n"
       "      > \"$dir/failed.tmp\" && mv \"$dir/failed.tmp\" \"$dir/failed\"\n"
       "    echo \"agrl-runs $task: agrl train failed (exit $rc); see $dir/train.log\"\n"
       "  fi\n"
       "}\n"
       "\n"
       "case \"$SLURM_ARRAY_TASK_ID\" in\n";
  for (int i : indices) {
    const SlurmRun& r = job.runs[static_cast<size_t>(i)];
    o << "  " << i << ")  # " << base::Printable(r.name) << "\n    run " << ShellWord(r.dir) << " "
      << ShellLine(r.train_args) << " ;;\n";
  }
  o << "  *) echo \"agrl-runs: no run for array index $SLURM_ARRAY_TASK_ID\" >&2; exit 1 ;;\n"
       "esac\n";
  return o.str();
}

std::string AggregateScript(const SlurmJob& job) {
  std::vector<std::string> cmd = {job.agrl};
  cmd.insert(cmd.end(), job.aggregate_args.begin(), job.aggregate_args.end());
  std::ostringstream o;
  o << "#!/bin/bash\n"
       "# agrl experiment --launcher slurm: the evaluations, figures, table, videos\n"
       "# and report, once every training run has ended (submitted with\n"
       "# --dependency=afterok on the runs' array). Runs that failed or never\n"
       "# finished are listed in the report; it covers the others.\n"
    << Header("agrl-aggregate", job.aggregate_minutes, "aggregate-%j.out", job) << UserLines(job)
    << "set -u\nexec " << ShellLine(cmd) << "\n";
  return o.str();
}

std::string FindProgram(const std::string& program) {
  if (program.find('/') != std::string::npos)
    return access(program.c_str(), X_OK) == 0 ? program : "";
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin:/bin");
  std::string d;
  while (std::getline(dirs, d, ':')) {
    std::string p = (d.empty() ? "." : d) + "/" + program;
    if (access(p.c_str(), X_OK) == 0) return p;
  }
  return "";
}

void RequireSbatch() {
  if (FindProgram("sbatch").empty())
    throw InputError(
        "error: --launcher slurm: 'sbatch' is not on PATH; run this on a Slurm login node, or "
        "install Slurm's client commands (Debian package slurm-client); --dry-run writes the "
        "scripts without submitting them");
}

std::string Sbatch(const std::string& script, const std::vector<std::string>& extra) {
  RequireSbatch();
  std::vector<std::string> words = {"sbatch", "--parsable"};
  words.insert(words.end(), extra.begin(), extra.end());
  words.push_back(script);
  std::string out;
  int rc = Capture(words, &out);
  std::string id = Trim(out);
  if (size_t semi = id.find(';'); semi != std::string::npos) id.resize(semi);  // id;cluster
  bool numeric = !id.empty() && id.find_first_not_of("0123456789") == std::string::npos;
  if (rc != 0 || !numeric)
    throw InputError("error: sbatch refused " + script + " (exit " + std::to_string(rc) +
                     "): " + Trim(out));
  return id;
}

namespace {

// `squeue --noheader ARGS...`: its output, or "" with `error` set when it
// cannot be asked. A job that has left the controller's memory is
// "invalid": not an error, only nothing in the queue.
std::string Squeue(std::vector<std::string> args, std::string* error) {
  if (FindProgram("squeue").empty()) {
    *error = "squeue is not on PATH (Debian package slurm-client)";
    return "";
  }
  args.insert(args.begin(), {"squeue", "--noheader"});
  std::string out;
  if (Capture(args, &out) != 0) {
    if (out.find("Invalid job id") == std::string::npos) *error = "squeue: " + Trim(out);
    return "";
  }
  return out;
}

}  // namespace

std::map<int, std::string> QueueStates(const std::string& array_id, std::string* error) {
  std::map<int, std::string> states;
  std::istringstream in(Squeue({"--array", "--jobs", array_id, "--format", "%K %T"}, error));
  std::string index, state;
  while (in >> index >> state) {
    char* end = nullptr;
    long k = std::strtol(index.c_str(), &end, 10);
    if (end != index.c_str() && *end == '\0') states[static_cast<int>(k)] = state;
  }
  return states;
}

std::string QueueState(const std::string& job_id, std::string* error) {
  return Trim(Squeue({"--jobs", job_id, "--format", "%T"}, error));
}

}  // namespace agrl::experiment
