#pragma once
// Child processes without a shell: every program agrl starts (gnuplot,
// sbatch, squeue, scontrol) gets an argument vector, never a command line,
// and its working directory and output files are set by the spawn itself.
// No name, path or title can reach a shell as code, because none is ever
// parsed by one.

#include <string>
#include <vector>

namespace agrl::experiment {

struct ProcessSpec {
  std::vector<std::string> argv;  ///< argv[0] is looked up on PATH when it holds no '/'
  std::string cwd;                ///< the child's working directory ("": agrl's own)
  /// Where the child's stdout and stderr go: "" keeps agrl's; a path is
  /// created (truncated) for it and never followed through a symbolic link.
  /// Relative paths are agrl's, not `cwd`'s.
  std::string stdout_path, stderr_path;
  bool capture = false;  ///< stdout and stderr together into RunProcess's `output`
  bool quiet = false;    ///< stdout and stderr to /dev/null (when not captured or redirected)
};

struct ProcessResult {
  bool started = false;  ///< false: the program could not be started (`error` says why)
  int exit_code = -1;    ///< its exit status when it exited
  int signal = 0;        ///< the signal that ended it, when one did
  std::string error;     ///< why it did not start, or how it ended when not with status 0
  bool ok() const { return started && signal == 0 && exit_code == 0; }
};

/// Runs the program to its end. `output` receives what it printed when
/// `spec.capture` is set.
ProcessResult RunProcess(const ProcessSpec& spec, std::string* output = nullptr);

/// "killed by SIGKILL", "exit 3": how a process with wait status `status`
/// ended, in words.
std::string DescribeWaitStatus(int status);

}  // namespace agrl::experiment
