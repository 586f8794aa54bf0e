#pragma once
// A program run in a pseudo-terminal, as a person's terminal would run it:
// bytes typed in, the screen's bytes read out, the window resized.

#include <termios.h>

#include <string>
#include <vector>

namespace agrl::testing {

class PtyProcess {
 public:
  /// Starts `args` (argv[0] the program) on a new pty of cols x rows cells
  /// with `env` added to the environment.
  PtyProcess(const std::vector<std::string>& args, int cols, int rows,
             const std::vector<std::string>& env = {});
  ~PtyProcess();  ///< SIGKILL if still running
  PtyProcess(const PtyProcess&) = delete;
  PtyProcess& operator=(const PtyProcess&) = delete;

  void Type(const std::string& bytes);
  /// Reads what the program wrote until `text` appears after byte `from`
  /// of the output (true) or `seconds` pass (false).
  bool WaitFor(const std::string& text, double seconds, size_t from = 0);
  /// Reads for `seconds`.
  void Drain(double seconds);
  /// All the program wrote so far.
  const std::string& output() const { return out_; }
  void Resize(int cols, int rows);
  void Signal(int sig);
  /// Waits for the end (reading all output): the exit code, or 128 + signal.
  int Wait(double seconds = 30);
  /// The terminal's settings as the program left them.
  struct termios Settings() const;
  int pid() const { return pid_; }

 private:
  void ReadSome(int timeout_ms);
  int pid_ = -1, master_ = -1;
  std::string out_;
  bool done_ = false;
  int status_ = -1;
};

}  // namespace agrl::testing
