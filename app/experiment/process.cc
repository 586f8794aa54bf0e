// Child processes without a shell. See process.h.

#include "app/experiment/process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

#include "base/printable.h"

extern char** environ;

namespace agrl::experiment {

std::string DescribeWaitStatus(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* abbrev = sigabbrev_np(sig);
    return "killed by " + (abbrev ? "SIG" + std::string(abbrev) : "signal " + std::to_string(sig)) +
           (WCOREDUMP(status) ? " (core dumped)" : "");
  }
  return "ended with wait status " + std::to_string(status);
}

ProcessResult RunProcess(const ProcessSpec& spec, std::string* output) {
  ProcessResult r;
  if (spec.argv.empty()) {
    r.error = "no program given";
    return r;
  }
  const std::string& program = spec.argv[0];
  std::vector<char*> argv;
  for (const std::string& w : spec.argv) argv.push_back(const_cast<char*>(w.c_str()));
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  int pipe_fd[2] = {-1, -1};
  const int flags = O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC;
  if (spec.capture) {
    if (pipe2(pipe_fd, O_CLOEXEC) != 0) {
      r.error = std::string("cannot make a pipe: ") + std::strerror(errno);
      posix_spawn_file_actions_destroy(&actions);
      return r;
    }
    posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 1);
    posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 2);
  } else {
    if (!spec.stdout_path.empty())
      posix_spawn_file_actions_addopen(&actions, 1, spec.stdout_path.c_str(), flags, 0644);
    else if (spec.quiet)
      posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    if (!spec.stderr_path.empty())
      posix_spawn_file_actions_addopen(&actions, 2, spec.stderr_path.c_str(), flags, 0644);
    else if (spec.quiet)
      posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  }
  // After the opens: relative output paths are agrl's, not the child's.
  if (!spec.cwd.empty()) posix_spawn_file_actions_addchdir_np(&actions, spec.cwd.c_str());
  // The child starts with default signal dispositions and an empty mask,
  // whatever agrl's handlers are.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

  pid_t pid = -1;
  const int err = posix_spawnp(&pid, program.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (spec.capture) close(pipe_fd[1]);
  if (err != 0) {
    if (spec.capture) close(pipe_fd[0]);
    r.error = "cannot start " + base::Printable(program) + ": " +
              (err == ENOENT ? std::string("not found on PATH") : std::strerror(err));
    return r;
  }
  r.started = true;
  if (spec.capture) {
    char buf[4096];
    if (output) output->clear();
    while (true) {
      const ssize_t n = read(pipe_fd[0], buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      // At most 1 MiB is kept: enough for any message, bounded for any program.
      if (output && output->size() < (size_t{1} << 20)) output->append(buf, static_cast<size_t>(n));
    }
    close(pipe_fd[0]);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      r.error = std::string("waitpid: ") + std::strerror(errno);
      return r;
    }
  }
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  // posix_spawnp reports a failed exec as exit 127 on some libcs.
  if (!r.ok()) r.error = base::Printable(program) + " " + DescribeWaitStatus(status);
  return r;
}

}  // namespace agrl::experiment
