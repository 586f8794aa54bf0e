#include "tests/support/pty.h"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>

namespace agrl::testing {

PtyProcess::PtyProcess(const std::vector<std::string>& args, int cols, int rows,
                       const std::vector<std::string>& env) {
  struct winsize ws = {};
  ws.ws_col = static_cast<unsigned short>(cols);
  ws.ws_row = static_cast<unsigned short>(rows);
  pid_ = forkpty(&master_, nullptr, nullptr, &ws);
  if (pid_ < 0) throw std::runtime_error("forkpty failed");
  if (pid_ == 0) {
    for (const std::string& e : env) putenv(const_cast<char*>(e.c_str()));
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
}

PtyProcess::~PtyProcess() {
  if (!done_ && pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  if (master_ >= 0) close(master_);
}

void PtyProcess::Type(const std::string& bytes) {
  ssize_t n = write(master_, bytes.data(), bytes.size());
  (void)n;
}

void PtyProcess::ReadSome(int timeout_ms) {
  struct pollfd p = {master_, POLLIN, 0};
  if (poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN)) {
    char buf[65536];
    ssize_t n = read(master_, buf, sizeof buf);
    if (n > 0) out_.append(buf, static_cast<size_t>(n));
  }
}

bool PtyProcess::WaitFor(const std::string& text, double seconds, size_t from) {
  auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (out_.find(text, from) == std::string::npos) {
    if (std::chrono::steady_clock::now() > end) return false;
    ReadSome(50);
  }
  return true;
}

void PtyProcess::Drain(double seconds) {
  auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) ReadSome(20);
}

void PtyProcess::Resize(int cols, int rows) {
  struct winsize ws = {};
  ws.ws_col = static_cast<unsigned short>(cols);
  ws.ws_row = static_cast<unsigned short>(rows);
  ioctl(master_, TIOCSWINSZ, &ws);  // the kernel sends SIGWINCH to the foreground group
}

void PtyProcess::Signal(int sig) { kill(pid_, sig); }

int PtyProcess::Wait(double seconds) {
  if (done_) return status_;
  auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    ReadSome(20);
    int st = 0;
    pid_t r = waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      Drain(0.1);
      done_ = true;
      status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      return status_;
    }
    if (std::chrono::steady_clock::now() > end) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      done_ = true;
      status_ = -1;
      return status_;
    }
  }
}

struct termios PtyProcess::Settings() const {
  // The slave's settings (the program's side), through its name.
  struct termios t = {};
  const char* name = ptsname(master_);
  int fd = name ? open(name, O_RDWR | O_NOCTTY) : -1;
  if (fd >= 0) {
    tcgetattr(fd, &t);
    close(fd);
  }
  return t;
}

}  // namespace agrl::testing
