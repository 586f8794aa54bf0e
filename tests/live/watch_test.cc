// agrl watch on a run that agrl train is writing: it follows progress.csv
// as it grows (read-only), says running and then done, shows the last
// evaluation and its sparklines; in a pseudo-terminal it refreshes and
// quits on q with the terminal restored. An experiment: one line per run.
// And agrl eval --view, the other live view of a run.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "tests/support/pty.h"
#include "tests/support/run.h"

namespace agrl::live {
namespace {

namespace fs = std::filesystem;
using testing::Agrl;
using testing::RunResult;
using testing::Src;

std::vector<std::string> TrainArgs(const std::string& dir, const std::string& config) {
  return {testing::AgrlBinary(),
          "train",
          "--task",
          Src("assets/tasks/task1.yaml"),
          "--env",
          "point",
          "--steps",
          "4000",
          "--num-demos",
          "10",
          "--config",
          config,
          "--out",
          dir};
}

std::string Listing(const std::string& dir) {
  std::string out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out += e.path().string() + " " +
           std::to_string(e.last_write_time().time_since_epoch().count()) + "\n";
  return out;
}

long long StepsShown(const std::string& screen) {
  std::smatch m;
  if (!std::regex_search(screen, m, std::regex("\\] +[0-9]+%  ([0-9,]+) / 4,000 env steps")))
    return -1;
  std::string digits;
  for (char c : std::string(m[1]))
    if (c != ',') digits += c;
  return std::stoll(digits);
}

TEST(Watch, FollowsARunBeingWritten) {
  const std::string dir = testing::TempDir(), run = dir + "/run";
  std::ofstream(dir + "/c.yaml") << "eval_every: 500\n";
  testing::Background train(TrainArgs(run, dir + "/c.yaml"));
  // While it trains: running, with a growing step count.
  long long first = -1, later = -1;
  bool saw_running = false;
  for (int i = 0; i < 600 && later <= first; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    RunResult w = Agrl({"watch", run, "--once", "--view", "none"});
    if (w.exit_code != 0) continue;  // the run directory not made yet
    ASSERT_EQ(w.err, "");
    if (w.out.find("   running   F (red & F (green & F blue))   point   preset fast") ==
        std::string::npos)
      continue;
    saw_running = true;
    const long long steps = StepsShown(w.out);
    if (steps <= 0) continue;
    if (first < 0)
      first = steps;
    else
      later = steps;
  }
  EXPECT_TRUE(saw_running);
  EXPECT_GT(later, first) << "the steps shown did not grow";
  RunResult done = train.Wait();
  ASSERT_EQ(done.exit_code, 0) << done.err;
  // Finished: done, every evaluation in the sparklines, the final video's frame named.
  const std::string before = Listing(run);
  RunResult w = Agrl({"watch", run, "--once", "--view", "symbols"});
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_NE(w.out.find("   done   "), std::string::npos) << w.out;
  EXPECT_NE(w.out.find("env steps   "), std::string::npos) << w.out;
  EXPECT_NE(w.out.find("last evaluation at "), std::string::npos) << w.out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(w.out, m, std::regex("success     ((▁|▂|▃|▄|▅|▆|▇|█)+)  best")))
      << w.out;
  EXPECT_EQ(std::string(m[1]).size() / 3, 9u);  // 9 evaluations: 0, 500, ..., 4000
  EXPECT_NE(w.out.find("frame       " + run + "/videos/final.mp4"), std::string::npos) << w.out;
  EXPECT_NE(w.out.find("\x1b[38;5;"), std::string::npos);  // the frame, in symbols
  EXPECT_EQ(Listing(run), before);                         // read-only

  // An experiment directory: one line per run.
  fs::create_directories(dir + "/exp/runs");
  fs::rename(run, dir + "/exp/runs/task1-ours-seed0");
  fs::create_directories(dir + "/exp/runs/task1-shaped-seed0");
  w = Agrl({"watch", dir + "/exp", "--once", "--view", "none"});
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_NE(w.out.find("experiment: 2 runs   1 done, 0 running, 1 queued"), std::string::npos)
      << w.out;
  EXPECT_TRUE(std::regex_search(w.out, std::regex("task1-ours-seed0 +done +4,[0-9]{3} / 4,000")))
      << w.out;
  EXPECT_TRUE(std::regex_search(w.out, std::regex("task1-shaped-seed0 +queued"))) << w.out;
}

TEST(Watch, BadDirectoriesAreNamed) {
  RunResult r = Agrl({"watch", "/nonexistent/run"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: /nonexistent/run is not a directory"), std::string::npos) << r.err;
  const std::string dir = testing::TempDir();
  r = Agrl({"watch", dir, "--once"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is neither a run directory"), std::string::npos) << r.err;
  r = Agrl({"watch", dir});  // no terminal
  EXPECT_EQ(r.exit_code, 2);
}

// A run being set up (its trainer holds the lock while it makes its
// demonstrations, before config.yaml): --once says so, the live view waits
// for it, and says when it stopped before training.
TEST(Watch, WaitsForARunBeingSetUp) {
  const std::string dir = testing::TempDir() + "/setting_up";
  fs::create_directories(dir);
  // As the trainer holds it: its pid inside, not inherited by children.
  int fd = open((dir + "/.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string pid = std::to_string(getpid());
  ASSERT_EQ(write(fd, pid.data(), pid.size()), static_cast<ssize_t>(pid.size()));
  RunResult once = Agrl({"watch", dir, "--once"});
  EXPECT_EQ(once.exit_code, 0) << once.err;
  EXPECT_NE(once.out.find("is being set up by pid " + std::to_string(getpid()) +
                          " (making its demonstrations)"),
            std::string::npos)
      << once.out;
  {
    testing::PtyProcess p({testing::AgrlBinary(), "watch", dir, "--interval", "0.1"}, 100, 30);
    ASSERT_TRUE(p.WaitFor("waiting for it to start training", 20)) << p.output();
    close(fd);  // the trainer went away without writing config.yaml
    EXPECT_EQ(p.Wait(20), 2);
    EXPECT_NE(p.output().find("stopped before it started training"), std::string::npos)
        << p.output();
  }
  fs::remove_all(dir);
}

// Interactive: it redraws as progress.csv grows, q quits, the terminal is restored.
TEST(WatchPty, RefreshesAndQuits) {
  const std::string dir = testing::TempDir(), run = dir + "/run";
  std::ofstream(dir + "/c.yaml") << "eval_every: 500\n";
  testing::Background train(TrainArgs(run, dir + "/c.yaml"));
  for (int i = 0; i < 400 && !fs::exists(run + "/progress.csv"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  testing::PtyProcess p(
      {testing::AgrlBinary(), "watch", run, "--view", "symbols", "--interval", "0.1"}, 100, 40,
      {"TERM=xterm-256color"});
  ASSERT_TRUE(p.WaitFor("q quits", 20)) << p.output();
  // Redrawn with more steps (or done) while training runs.
  const size_t first = p.output().size();
  EXPECT_TRUE(p.WaitFor("env steps", 30, first)) << p.output().substr(first);
  EXPECT_EQ(train.Wait().exit_code, 0);
  EXPECT_TRUE(p.WaitFor("   done   ", 30)) << p.output().substr(p.output().size() - 400);
  p.Type("q");
  EXPECT_EQ(p.Wait(), 0);
  struct termios t = p.Settings();
  EXPECT_TRUE((t.c_lflag & ICANON) && (t.c_lflag & ECHO));
  EXPECT_NE(p.output().find("\x1b[?1049l"), std::string::npos);
}

// agrl eval --view: the episodes drawn live with the automaton's state;
// space pauses (and says so at once), n skips to the next episode, q stops
// watching while the evaluation goes on to print its results.
TEST(EvalViewPty, DrawsPausesSkipsAndStopsWatching) {
  const std::string dir = testing::TempDir(), run = dir + "/run";
  std::ofstream(dir + "/c.yaml") << "eval_every: 2000\neval_episodes: 2\n";
  RunResult trained = testing::Run(TrainArgs(run, dir + "/c.yaml"));
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  testing::PtyProcess p(
      {testing::AgrlBinary(), "eval", run, "--episodes", "6", "--view", "symbols"}, 100, 40,
      {"TERM=xterm-256color"});
  ASSERT_TRUE(p.WaitFor("episode 1 of 6   step", 30)) << p.output();
  EXPECT_TRUE(p.WaitFor("space pause  n next episode  q stop watching", 5));
  p.Type(" ");
  EXPECT_TRUE(p.WaitFor("   paused", 5)) << p.output().substr(p.output().size() - 600);
  p.Type(" ");
  p.Type("n");
  EXPECT_TRUE(p.WaitFor("episode 2 of 6   step", 10)) << p.output().substr(p.output().size() - 600);
  p.Type("q");
  EXPECT_TRUE(p.WaitFor("success rate", 30)) << p.output().substr(p.output().size() - 600);
  EXPECT_EQ(p.Wait(), 0);
  EXPECT_NE(p.output().find("episodes 6"), std::string::npos);
  struct termios t = p.Settings();
  EXPECT_TRUE((t.c_lflag & ICANON) && (t.c_lflag & ECHO));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace agrl::live
