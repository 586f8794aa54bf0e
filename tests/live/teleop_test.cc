// agrl teleop: key logs replay bit for bit; the interactive mode in a
// pseudo-terminal (keys in, frames out, resizes, the terminal restored on
// every exit); --append refuses another task; a kill -9 loses only the
// demonstration in progress.

#include <gtest/gtest.h>
#include <signal.h>
#include <termios.h>

#include <filesystem>
#include <fstream>

#include "sim/demo_file.h"
#include "tests/support/pty.h"
#include "tests/support/run.h"

namespace agrl::live {
namespace {

namespace fs = std::filesystem;
using testing::Agrl;
using testing::RunResult;
using testing::Src;

std::string Write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

RunResult Replay(const std::string& keys, const std::string& out, const std::string& task,
                 std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"teleop", "--task", Src(task), "--keys", keys, "--out", out};
  args.insert(args.end(), extra.begin(), extra.end());
  return Agrl(args);
}

// The example log (10 demonstrations of task 1 on the arm by the stand-in
// person) gives 10 satisfying demonstrations, and the same bytes twice.
TEST(TeleopKeyLog, ReplayIsBitExact) {
  const std::string dir = testing::TempDir();
  const std::string keys = Src("examples/teleop/task1_arm.keys");
  RunResult a = Replay(keys, dir + "/a.h5", "assets/tasks/task1.yaml");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.out.find("kept 10 demonstrations"), std::string::npos) << a.out;
  RunResult b = Replay(keys, dir + "/b.h5", "assets/tasks/task1.yaml");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const std::string bytes = testing::Slurp(dir + "/a.h5");
  ASSERT_FALSE(bytes.empty());
  EXPECT_TRUE(bytes == testing::Slurp(dir + "/b.h5"));
  RunResult info = Agrl({"demos", "info", dir + "/a.h5", "--json"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("\"demos\": 10, \"satisfied\": 10"), std::string::npos) << info.out;
  // Human demonstrations are written as generated ones are: q, rewards, the scene.
  sim::DemoFile f = sim::ReadDemoFile(dir + "/a.h5");
  EXPECT_EQ(f.env, "arm");
  EXPECT_NE(f.scene.find("urdf_hash"), std::string::npos);
  ASSERT_EQ(f.demos.size(), 10u);
  for (const auto& d : f.demos) {
    EXPECT_EQ(d.q.size(), d.length() + 1);
    EXPECT_EQ(d.rewards.size(), d.length());
  }
}

TEST(TeleopKeyLog, BadLogsNameTheLine) {
  const std::string dir = testing::TempDir();
  struct Case {
    std::string log, message;
  };
  const std::vector<Case> cases = {
      {"# seed 0\n3 w\n4 jump\n", ":3: error: 'jump' is not a teleop key; expected one of w, s"},
      {"5 w\n2 s\n", ":2: error: step 2 comes after step 5; steps must not decrease"},
      {"x w\n", ":1: error: 'x' is not a control step; expected 'STEP KEY', e.g. '37 w'"},
      {"1 w s\n", ":1: error: expected 'STEP KEY', e.g. '37 w', got '1 w s'"},
      {"# seed many\n", ":1: error: '# seed many' is not a number"},
  };
  for (const Case& c : cases) {
    const std::string log = Write(dir + "/bad.keys", c.log), out = dir + "/bad.h5";
    RunResult r = Replay(log, out, "assets/tasks/task1.yaml");
    EXPECT_EQ(r.exit_code, 2) << c.log;
    EXPECT_NE(r.err.find(log + c.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

// Two demonstrations on the point world: one kept unsatisfied (a second
// Enter), one undone; then --append adds to the file of the same task and
// refuses another task's.
TEST(Teleop, UndoAppendAndRefusals) {
  const std::string dir = testing::TempDir(), out = dir + "/h.h5";
  const std::string log = Write(dir + "/a.keys",
                                "# seed 4\n0 w\n10 enter\n10 enter\n"  // unsatisfied, kept anyway
                                "11 a\n20 enter\n21 enter\n"           // a second one
                                "22 u\n23 q\n");                       // undone
  RunResult r = Replay(log, out, "assets/tasks/task1.yaml", {"--env", "point"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("kept 1 demonstrations"), std::string::npos) << r.out;
  sim::DemoFile f = sim::ReadDemoFile(out);
  ASSERT_EQ(f.demos.size(), 1u);
  EXPECT_EQ(f.demos[0].length(), 10);

  // Without --append an existing file is never overwritten.
  r = Replay(log, out, "assets/tasks/task1.yaml", {"--env", "point"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(out + " exists; --append adds to it"), std::string::npos) << r.err;
  // --append of the same task and scene adds.
  r = Replay(log, out, "assets/tasks/task1.yaml", {"--env", "point", "--append"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(2 in all)"), std::string::npos) << r.out;
  // Another task, or another robot, is refused; the file is unchanged.
  const std::string before = testing::Slurp(out);
  r = Replay(log, out, "assets/tasks/task2.yaml", {"--env", "point", "--append"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--append: " + out +
                       " holds demonstrations of 'F (red & F (green & F "
                       "blue))', this task is"),
            std::string::npos)
      << r.err;
  r = Replay(log, out, "assets/tasks/task1.yaml", {"--env", "arm", "--append"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("was recorded in another scene or with another robot"), std::string::npos)
      << r.err;
  EXPECT_TRUE(testing::Slurp(out) == before);
  // Undo only takes back what this session kept.
  const std::string undo = Write(dir + "/u.keys", "0 u\n1 q\n");
  r = Replay(undo, out, "assets/tasks/task1.yaml", {"--env", "point", "--append"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(testing::Slurp(out) == before);
}

std::vector<std::string> TeleopArgs(const std::string& out, const std::string& view) {
  return {testing::AgrlBinary(),
          "teleop",
          "--task",
          Src("assets/tasks/task1.yaml"),
          "--env",
          "point",
          "--out",
          out,
          "--view",
          view};
}

bool Canonical(const struct termios& t) {
  return (t.c_lflag & ICANON) && (t.c_lflag & ECHO) && (t.c_lflag & ISIG);
}

// A person's session: frames come, keys move the robot, Enter keeps, a
// resize re-lays the screen, q quits; the terminal is as it was, and the
// key log it wrote replays to the same file.
TEST(TeleopPty, KeysInFramesOutResizeAndRestore) {
  const std::string dir = testing::TempDir(), out = dir + "/live.h5";
  testing::PtyProcess p(TeleopArgs(out, "symbols"), 100, 36, {"TERM=xterm-256color"});
  ASSERT_TRUE(p.WaitFor("ready: a motion key starts recording", 20)) << p.output();
  EXPECT_NE(p.output().find("\x1b[?1049h"), std::string::npos);  // the alternate screen
  EXPECT_NE(p.output().find("\x1b[38;5;"), std::string::npos);   // coloured cells
  EXPECT_TRUE(!Canonical(p.Settings()));                         // raw while it runs
  p.Type("r");  // up: away from every disk, however long it runs
  ASSERT_TRUE(p.WaitFor("recording   step", 10)) << p.output().substr(p.output().size() - 500);
  p.Drain(0.3);
  p.Type("\r");
  ASSERT_TRUE(p.WaitFor("not satisfied: ended in q0, which needs red", 10));
  p.Type("\r");
  ASSERT_TRUE(p.WaitFor("kept demonstration 1", 10));
  const size_t before = p.output().size();
  p.Resize(60, 20);
  ASSERT_TRUE(p.WaitFor("\x1b[2J", 10, before));  // cleared and drawn anew
  // From the clearing on (a frame begun before the resize may still end at
  // the old width), no text line is wider than 60 columns: the help line is cut.
  const size_t cleared = p.output().find("\x1b[2J", before);
  p.Drain(0.5);
  const std::string help = "w/s x  a/d y  r/f z  space stop  +/- speed  Enter keep  Backspace";
  EXPECT_NE(p.output().find(help.substr(0, 60) + "\x1b[K", cleared), std::string::npos);
  EXPECT_EQ(p.output().find(help.substr(0, 61), cleared), std::string::npos);
  p.Type("q");
  EXPECT_EQ(p.Wait(), 0) << p.output().substr(p.output().size() - 300);
  EXPECT_NE(p.output().find("\x1b[?25h\x1b[?1049l"),
            std::string::npos);  // cursor back, screen back
  EXPECT_TRUE(Canonical(p.Settings()));
  EXPECT_NE(p.output().find("kept 1 demonstrations in " + out), std::string::npos);

  const std::string log = dir + "/live.keys";
  ASSERT_TRUE(fs::exists(log));
  RunResult r = Replay(log, dir + "/replayed.h5", "assets/tasks/task1.yaml", {"--env", "point"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(testing::Slurp(out) == testing::Slurp(dir + "/replayed.h5"));
}

// SIGTERM, SIGHUP and a crash signal each leave the terminal as it was.
TEST(TeleopPty, SignalsRestoreTheTerminal) {
  for (int sig : {SIGTERM, SIGHUP, SIGSEGV}) {
    const std::string dir = testing::TempDir();
    testing::PtyProcess p(TeleopArgs(dir + "/s.h5", "none"), 80, 24, {"TERM=xterm-256color"});
    ASSERT_TRUE(p.WaitFor("ready: a motion key starts recording", 20)) << sig;
    EXPECT_TRUE(!Canonical(p.Settings()));
    p.Signal(sig);
    int code = p.Wait();
    if (sig == SIGSEGV)
      EXPECT_EQ(code, 128 + SIGSEGV);
    else
      EXPECT_EQ(code, 2) << sig;  // "interrupted"
    EXPECT_TRUE(Canonical(p.Settings())) << sig;
    EXPECT_NE(p.output().find("\x1b[?1049l"), std::string::npos) << sig;
  }
}

// Ctrl-Z in a shell with job control: the shell gets its terminal back
// (cooked) while the robot waits; `fg` makes it raw again and redrawn.
TEST(TeleopPty, CtrlZAndFg) {
  const std::string dir = testing::TempDir();
  testing::PtyProcess sh({"/bin/bash", "--norc", "--noprofile", "-i"}, 80, 24,
                         {"TERM=xterm-256color", "PS1=$ "});
  ASSERT_TRUE(sh.WaitFor("$ ", 10));
  std::string cmd;
  for (const std::string& a : TeleopArgs(dir + "/z.h5", "none")) cmd += a + " ";
  sh.Type(cmd + "\r");
  ASSERT_TRUE(sh.WaitFor("ready: a motion key starts recording", 20)) << sh.output();
  EXPECT_FALSE(Canonical(sh.Settings()));
  size_t before = sh.output().size();
  sh.Type("\x1a");  // Ctrl-Z: a byte in raw mode; teleop stops itself
  ASSERT_TRUE(sh.WaitFor("Stopped", 10, before)) << sh.output().substr(before);
  EXPECT_NE(sh.output().find("\x1b[?1049l", before), std::string::npos);  // the screen back
  before = sh.output().size();
  sh.Type("stty -a\r");  // what a command run from the shell now gets
  ASSERT_TRUE(sh.WaitFor("icanon", 10, before));
  EXPECT_NE(sh.output().find(" icanon", before), std::string::npos) << sh.output().substr(before);
  EXPECT_EQ(sh.output().find("-icanon", before), std::string::npos) << sh.output().substr(before);
  before = sh.output().size();
  sh.Type("fg\r");
  ASSERT_TRUE(sh.WaitFor("ready: a motion key starts recording", 10, before))
      << sh.output().substr(before);
  EXPECT_FALSE(Canonical(sh.Settings()));
  before = sh.output().size();
  sh.Type("q");
  ASSERT_TRUE(sh.WaitFor("kept no demonstrations", 10, before)) << sh.output().substr(before);
  sh.Type("exit\r");
  EXPECT_EQ(sh.Wait(), 0);
}

// kill -9 while recording the second demonstration: the first is intact
// and nothing half-written is left beside it.
TEST(TeleopPty, KillDashNineKeepsTheLastKeptDemonstration) {
  const std::string dir = testing::TempDir(), out = dir + "/k.h5";
  testing::PtyProcess p(TeleopArgs(out, "none"), 80, 24, {"TERM=xterm-256color"});
  ASSERT_TRUE(p.WaitFor("ready", 20));
  p.Type("r");
  p.Drain(0.4);
  p.Type("\r");
  ASSERT_TRUE(p.WaitFor("Enter keeps it anyway", 10));
  p.Type("\r");
  ASSERT_TRUE(p.WaitFor("kept demonstration 1", 10));
  const std::string kept = testing::Slurp(out);
  p.Type("w");
  p.Drain(0.5);
  p.Signal(SIGKILL);
  EXPECT_EQ(p.Wait(), 128 + SIGKILL);
  EXPECT_TRUE(testing::Slurp(out) == kept);
  sim::DemoFile f = sim::ReadDemoFile(out);
  EXPECT_EQ(f.demos.size(), 1u);
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    // The demo file, its key log and its one-writer lock (k.h5.lock).
    EXPECT_TRUE(name == "k.h5" || name == "k.keys" || name == "k.h5.lock") << name;
  }
}

}  // namespace
}  // namespace agrl::live
