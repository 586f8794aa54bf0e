// A run is what it says, and its trainers die with their experiment:
// hostile names through train, eval and plot; a task path with " #" in
// config.yaml; a checkpoint copied from another seed's run; an edited task
// file after training; an experiment killed with SIGKILL and resumed while a
// writer holds a run. Point-world runs of a few hundred steps.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/task/io.h"
#include "tests/support/run.h"

namespace agrl {
namespace {

namespace fs = std::filesystem;
using testing::Agrl;
using testing::RunResult;
using testing::Src;

void Write(const fs::path& p, const std::string& text) { testing::WriteText(p.string(), text); }
std::string Slurp(const fs::path& p) { return testing::Slurp(p.string()); }

bool Pwned(const fs::path& dir) { return testing::Pwned(dir.string()); }

RunResult AgrlIn(const fs::path& dir, std::vector<std::string> args) {
  return testing::AgrlIn(dir.string(), std::move(args));
}

// A short point-world run: 600 env steps, no videos during training.
std::vector<std::string> Train(const std::string& task, const fs::path& out, int seed = 0) {
  return {"train",
          "--task",
          task,
          "--env",
          "point",
          "--steps",
          "600",
          "--video-every",
          "0",
          "--seed",
          std::to_string(seed),
          "--out",
          out.string()};
}

// Names with quotes, $(...), backquotes, ;, #, a leading -, non-ASCII and
// gnuplot's system(): a run trained from a task file of that name, and a
// figure plotted to a file of that name. Control characters are refused for
// outputs (they cannot be written into the scripts, logs and YAML).
TEST(HostileNames, TrainEvalAndPlotTakeThemAsNames) {
  const fs::path dir = testing::TempDir();
  // One name holds the characters that matter anywhere in it; those that
  // matter at the start of a name (gnuplot's |, <, a leading -) have their
  // own, and their figures are also given as names relative to the working
  // directory, where the first character is the name's own.
  const std::vector<std::string> names = {
      "a b q'uote $(touch PWNED) `touch PWNED` x;touch PWNED hash #1 n\xc3\xa9 $x", "-leading",
      "q'.system('touch PWNED').'", "|touch PWNED", "<touch PWNED"};
  for (const std::string& name : names) {
    const fs::path sub = dir / ("case" + std::to_string(&name - names.data()));
    fs::create_directories(sub);
    const fs::path task = sub / (name + ".yaml");
    testing::CopyTask1(task.string());
    const fs::path run = sub / ("run " + name);
    RunResult r = AgrlIn(sub, Train(task.string(), run));
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    // config.yaml reads back as the path it was given.
    EXPECT_EQ(YAML::LoadFile((run / "config.yaml").string())["task"].as<std::string>(),
              task.string());
    RunResult e = AgrlIn(sub, {"eval", run.string(), "--episodes", "2", "--json"});
    EXPECT_EQ(e.exit_code, 0) << name << ": " << e.err;
    const fs::path fig = sub / (name + ".png");
    RunResult p = AgrlIn(sub, {"plot", run.string(), "--out", fig.string()});
    EXPECT_EQ(p.exit_code, 0) << name << ": " << p.err;
    EXPECT_TRUE(fs::exists(fig)) << name;
    EXPECT_TRUE(fs::exists(fig.parent_path() / (fig.stem().string() + ".svg"))) << name;
    RunResult rel = AgrlIn(sub, {"plot", run.string(), "--out", name + " rel.png"});
    EXPECT_EQ(rel.exit_code, 0) << name << ": " << rel.err;
    EXPECT_TRUE(fs::exists(sub / (name + " rel.png"))) << name;
    // watch shows the run under its name, escaped where it must be.
    RunResult w = AgrlIn(sub, {"watch", run.string(), "--once", "--view", "none"});
    EXPECT_EQ(w.exit_code, 0) << name << ": " << w.err;
    EXPECT_FALSE(Pwned(dir)) << name;
  }
  for (const std::string& name :
       {std::string("new\nline"), std::string("tab\tx"), std::string("esc\x1b[2J")}) {
    RunResult p = AgrlIn(dir, {"plot", (dir / "case0" / ("run " + names[0])).string(), "--out",
                               (dir / (name + ".png")).string()});
    EXPECT_EQ(p.exit_code, 2) << p.err;
    EXPECT_NE(p.err.find("control character"), std::string::npos) << p.err;
    RunResult t = AgrlIn(dir, Train(Src("assets/tasks/task1.yaml"), dir / name));
    EXPECT_EQ(t.exit_code, 2) << t.err;
    EXPECT_FALSE(fs::exists(dir / name));
  }
  EXPECT_FALSE(Pwned(dir));
}

// The commands around demonstrations take hostile names as names: demos
// generate, info and import, replay, filmstrip, rollout and render, each
// with its input and its output named so (one name holding every shell and
// YAML character at once, one that begins with -); control characters in
// an output are refused before anything is written.
TEST(HostileNames, DemosReplayFilmstripRolloutAndRenderTakeThemAsNames) {
  const fs::path dir = testing::TempDir();
  const std::vector<std::string> names = {
      "a b 'q' \"d\" $(touch PWNED) `touch PWNED` ;touch PWNED #1 n\xc3\xa9 $x", "-leading"};
  for (const std::string& name : names) {
    const fs::path sub = dir / ("demos " + std::to_string(&name - names.data()) + " " + name);
    fs::create_directories(sub);
    const fs::path task = sub / (name + ".yaml"), demos = sub / (name + ".h5");
    testing::CopyTask1(task.string());
    auto ok = [&](const std::vector<std::string>& args, const fs::path& made) {
      RunResult r = AgrlIn(sub, args);
      EXPECT_EQ(r.exit_code, 0) << args[0] << " " << name << ": " << r.err;
      if (!made.empty()) {
        EXPECT_TRUE(fs::exists(made)) << args[0] << " " << made;
      }
      EXPECT_FALSE(Pwned(dir)) << args[0] << " " << name;
      return r;
    };
    ok({"demos", "generate", "--task", task.string(), "--env", "point", "--n", "2", "--out",
        demos.string()},
       demos);
    RunResult info = ok({"demos", "info", demos.string()}, {});
    EXPECT_NE(info.out.find(demos.string()), std::string::npos) << info.out;
    ok({"replay", demos.string(), "--demo", "0", "--size", "160x90", "--out",
        (sub / (name + ".mp4")).string()},
       sub / (name + ".mp4"));
    ok({"filmstrip", demos.string(), "--demo", "0", "--size", "160x90", "--out",
        (sub / (name + " strip.png")).string()},
       sub / (name + " strip.png"));
    ok({"rollout", "--task", task.string(), "--env", "point", "--csv",
        (sub / (name + ".csv")).string()},
       sub / (name + ".csv"));
    ok({"render", "--task", task.string(), "--env", "point", "--size", "160x90", "--out",
        (sub / (name + ".png")).string()},
       sub / (name + ".png"));
    std::string csv =
        "demo,x,y,z,red_x,red_y,red_z,green_x,green_y,green_z,blue_x,blue_y,blue_z,"
        "a0,a1,a2\n";
    for (int t = 0; t < 3; ++t)
      csv += "0,0.6," + std::to_string(0.1 * t) + ",0.2,0.6,0,0,0.7,0.2,0,0.6,0.3,0,0,0.1,0\n";
    Write(sub / (name + " in.csv"), csv);
    ok({"demos", "import", (sub / (name + " in.csv")).string(), "--task", task.string(), "--env",
        "point", "--out", (sub / (name + " imported.h5")).string()},
       sub / (name + " imported.h5"));
  }
  const fs::path demos = dir / ("demos 0 " + names[0]) / (names[0] + ".h5");
  for (const std::string& bad : {std::string("new\nline"), std::string("esc\x1b[2J")}) {
    const std::string out = (dir / (bad + ".png")).string();
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"filmstrip", demos.string(), "--out", out},
          {"replay", demos.string(), "--demo", "0", "--out", (dir / (bad + ".mp4")).string()},
          {"demos", "generate", "--task", Src("assets/tasks/task1.yaml"), "--env", "point", "--n",
           "2", "--out", (dir / (bad + ".h5")).string()},
          {"rollout", "--task", Src("assets/tasks/task1.yaml"), "--env", "point", "--csv",
           (dir / (bad + ".csv")).string()}}) {
      RunResult r = AgrlIn(dir, args);
      EXPECT_EQ(r.exit_code, 2) << args[0] << ": " << r.err;
      EXPECT_NE(r.err.find("control character"), std::string::npos) << args[0] << ": " << r.err;
    }
    for (const char* ext : {".png", ".mp4", ".h5", ".csv"})
      EXPECT_FALSE(fs::exists(dir / (bad + ext))) << bad << ext;
  }
  EXPECT_FALSE(Pwned(dir));
}

// eval uses the run's recorded formula and predicates and says so when the
// task file has changed since.
TEST(RunIntegrity, EvalUsesTheRecordedTaskWhenTheFileChanged) {
  const fs::path dir = testing::TempDir();
  const fs::path task = dir / "task.yaml";
  testing::CopyTask1(task.string());
  const fs::path run = dir / "run";
  ASSERT_EQ(Agrl(Train(task.string(), run)).exit_code, 0);
  RunResult before = Agrl({"eval", run.string(), "--episodes", "5", "--json"});
  ASSERT_EQ(before.exit_code, 0) << before.err;
  std::string text = Slurp(task);
  const std::string red = "red: \"dist_red < 0.05\"";
  ASSERT_NE(text.find(red), std::string::npos);
  text.replace(text.find(red), red.size(), "red: \"dist_red < -5\"");
  Write(task, text);
  RunResult after = Agrl({"eval", run.string(), "--episodes", "5", "--json"});
  ASSERT_EQ(after.exit_code, 0) << after.err;
  EXPECT_EQ(after.out, before.out);
  EXPECT_NE(after.err.find("has changed since the run was made"), std::string::npos) << after.err;
  EXPECT_NE(after.err.find("config.yaml"), std::string::npos) << after.err;
}

// A checkpoint resumes only the run that wrote it.
TEST(RunIntegrity, ACheckpointFromAnotherSeedIsRefused) {
  const fs::path dir = testing::TempDir();
  const std::string task = Src("assets/tasks/task1.yaml");
  for (int seed : {0, 1}) {
    std::vector<std::string> args = Train(task, dir / ("s" + std::to_string(seed)), seed);
    args.insert(args.end(), {"--stop-after", "300"});
    RunResult r = Agrl(args);
    ASSERT_TRUE(fs::exists(dir / ("s" + std::to_string(seed)) / "checkpoints" / "last.h5"))
        << r.err;
  }
  fs::copy_file(dir / "s1" / "checkpoints" / "last.h5", dir / "s0" / "checkpoints" / "last.h5",
                fs::copy_options::overwrite_existing);
  std::vector<std::string> resume = Train(task, dir / "s0", 0);
  resume.push_back("--resume");
  RunResult r = Agrl(resume);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("the checkpoint was written by another run"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("seed: 1, now 0"), std::string::npos) << r.err;
}

// kill -9 of an experiment: its trainer gets SIGTERM, checkpoints and ends
// (no orphan); a --resume while a writer holds a run leaves that run alone.
TEST(RunIntegrity, TrainersDieWithTheirExperimentAndResumeRespectsALiveWriter) {
  const fs::path dir = testing::TempDir();
  const fs::path exp = dir / "exp";
  const std::vector<std::string> args = {testing::AgrlBinary(),
                                         "experiment",
                                         "--env",
                                         "point",
                                         "--tasks",
                                         "1",
                                         "--methods",
                                         "ours-no-demo",
                                         "--seeds",
                                         "1",
                                         "--steps",
                                         "200000",
                                         "--jobs",
                                         "1",
                                         "--out",
                                         exp.string()};
  const fs::path lock = exp / "runs" / "task1-ours-no-demo-seed3" / ".lock";
  {
    testing::Background experiment(args);
    // Until the trainer holds its run's lock (bounded: 600 s).
    auto started = [&] {
      return !task::LockHolder(lock.string()).empty() &&
             fs::exists(lock.parent_path() / "progress.csv");
    };
    for (int i = 0; i < 6000 && !started(); ++i) usleep(100000);
    ASSERT_FALSE(task::LockHolder(lock.string()).empty()) << "the trainer never started";
    experiment.Signal(SIGKILL);
    experiment.Wait();
  }
  // The trainer follows (bounded: 600 s): the lock is free again.
  for (int i = 0; i < 6000 && !task::LockHolder(lock.string()).empty(); ++i) usleep(100000);
  EXPECT_TRUE(task::LockHolder(lock.string()).empty()) << "the trainer outlived its experiment";
  // A writer holds the run: --resume refuses to touch it.
  const int fd = open(lock.c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string before = Slurp(lock.parent_path() / "config.yaml");
  std::vector<std::string> resume(args.begin() + 1, args.end());
  resume.push_back("--resume");
  RunResult r = Agrl(resume);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE((r.out + r.err).find("is being written by another agrl process"), std::string::npos)
      << r.out << r.err;
  EXPECT_EQ(Slurp(lock.parent_path() / "config.yaml"), before);
  EXPECT_FALSE(before.empty());
  close(fd);
}

}  // namespace
}  // namespace agrl
