#include "tests/support/run.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace agrl::testing {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

namespace {

// Every TempDir() of this process, removed with its contents at exit
// (unless AGRL_KEEP_TEST_DIRS is set, to look into a failure). A child
// that forked from a test and exits normally removes nothing: the owner's
// pid is checked.
struct TempDirs {
  pid_t owner = getpid();
  std::vector<std::string> dirs;
};

TempDirs& Registry() {
  static TempDirs* r = [] {
    auto* t = new TempDirs;
    std::atexit([] {
      TempDirs& d = Registry();
      const char* keep = std::getenv("AGRL_KEEP_TEST_DIRS");
      if (getpid() != d.owner || (keep != nullptr && *keep != '\0')) return;
      std::error_code ec;
      for (const std::string& dir : d.dirs) std::filesystem::remove_all(dir, ec);
    });
    return t;
  }();
  return *r;
}

}  // namespace

std::string TempDir() {
  std::string tmpl = "/tmp/agrl_test_XXXXXX";
  if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  Registry().dirs.push_back(tmpl);
  return tmpl;
}

RunResult Run(const std::vector<std::string>& args) {
  Background b(args);
  return b.Wait();
}

Background::Background(const std::vector<std::string>& args) {
  dir_ = TempDir();
  const std::string out_path = dir_ + "/out", err_path = dir_ + "/err";
  pid_ = fork();
  if (pid_ == 0) {
    setpgid(0, 0);  // its own process group: a signal to it reaches no test
    int in = open("/dev/null", O_RDONLY);
    int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(in, 0);
    dup2(out, 1);
    dup2(err, 2);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
}

Background::~Background() {
  if (!done_ && pid_ > 0) {
    kill(pid_, SIGKILL);
    Wait();
  }
  std::remove((dir_ + "/out").c_str());
  std::remove((dir_ + "/err").c_str());
  rmdir(dir_.c_str());
}

void Background::Signal(int signal) {
  if (!done_) kill(pid_, signal);
}

RunResult Background::Wait() {
  if (done_) return result_;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  done_ = true;
  result_.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result_.out = Slurp(dir_ + "/out");
  result_.err = Slurp(dir_ + "/err");
  return result_;
}

bool Background::WaitForStderr(const std::string& text, double seconds) {
  for (int i = 0; i < static_cast<int>(seconds * 100); ++i) {
    if (Slurp(dir_ + "/err").find(text) != std::string::npos) return true;
    int status = 0;
    if (!done_ && waitpid(pid_, &status, WNOHANG) == pid_) {
      done_ = true;
      result_.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      result_.out = Slurp(dir_ + "/out");
      result_.err = Slurp(dir_ + "/err");
      return result_.err.find(text) != std::string::npos;
    }
    usleep(10000);
  }
  return false;
}

std::string AgrlBinary() {
  const char* b = std::getenv("AGRL_BINARY");
  // Absolute: a test may run it from another working directory.
  return std::filesystem::absolute(b != nullptr ? b : "build/app/agrl").string();
}

std::string SourceDir() {
  const char* s = std::getenv("AGRL_SOURCE_DIR");
  return s != nullptr ? s : ".";
}

RunResult Agrl(std::vector<std::string> args) {
  args.insert(args.begin(), AgrlBinary());
  return Run(args);
}

std::string Src(const std::string& relative) { return SourceDir() + "/" + relative; }

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

bool Pwned(const std::string& dir) {
  std::error_code ec;
  for (std::filesystem::recursive_directory_iterator it(dir, ec), end; !ec && it != end;
       it.increment(ec))
    if (it->path().filename() == "PWNED") return true;
  return false;
}

RunResult AgrlIn(const std::string& dir, std::vector<std::string> args) {
  args.insert(args.begin(), {"env", "-C", dir, AgrlBinary()});
  return Run(args);
}

int VideoFrames(const std::string& path) {
  RunResult r = Run({"ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                     "-show_entries", "stream=nb_read_frames", "-of", "csv=p=0", path});
  if (r.exit_code != 0) return -1;
  return std::stoi(r.out);
}

void CopyTask1(const std::string& dest) {
  std::string text = Slurp(Src("assets/tasks/task1.yaml"));
  const std::string rel = "../scenes/";
  if (size_t at = text.find(rel); at != std::string::npos)
    text.replace(at, rel.size(), std::filesystem::absolute(Src("assets/scenes")).string() + "/");
  WriteText(dest, text);
}

}  // namespace agrl::testing
