#pragma once
// Runs the agrl binary (or any command) for CLI tests and captures its output.

#include <string>
#include <vector>

namespace agrl::testing {

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `args` (argv[0] is the program) without a shell; no stdin.
RunResult Run(const std::vector<std::string>& args);

/// A command running in the background, its output captured.
class Background {
 public:
  explicit Background(const std::vector<std::string>& args);
  ~Background();  ///< kills it (SIGKILL) if still running
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;
  int pid() const { return pid_; }
  /// Sends `signal`.
  void Signal(int signal);
  /// Waits for it to end: exit code, or 128 + the signal that ended it.
  RunResult Wait();
  /// Whether `text` has appeared in its stderr (polled; false after
  /// `seconds` without it or when it ended).
  bool WaitForStderr(const std::string& text, double seconds);

 private:
  int pid_ = -1;
  std::string dir_;
  bool done_ = false;
  RunResult result_;
};

/// The agrl binary under test ($AGRL_BINARY, set by ctest).
std::string AgrlBinary();
/// The source tree ($AGRL_SOURCE_DIR).
std::string SourceDir();
/// A file's bytes ("" when it cannot be read).
std::string Slurp(const std::string& path);

/// A fresh temporary directory for one test.
std::string TempDir();

/// The agrl binary run with `args`.
RunResult Agrl(std::vector<std::string> args);
/// A path in the source tree.
std::string Src(const std::string& relative);
/// Writes `text` to `path` (created or truncated).
void WriteText(const std::string& path, const std::string& text);
/// Whether a file named PWNED is anywhere under `dir`: what a hostile name
/// that ran as a command (touch PWNED) would have made.
bool Pwned(const std::string& dir);
/// The agrl binary run with `args` in the working directory `dir` (a shell
/// there would make PWNED in it).
RunResult AgrlIn(const std::string& dir, std::vector<std::string> args);

/// The frames of a video's first stream, counted by ffprobe (-1 when it
/// cannot read the file).
int VideoFrames(const std::string& path);
/// The paper's task 1 (assets/tasks/task1.yaml) copied to `dest`, its scene
/// named by an absolute path so that the copy works from anywhere.
void CopyTask1(const std::string& dest);

}  // namespace agrl::testing
