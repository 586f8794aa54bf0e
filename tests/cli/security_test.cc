// Security and faults, round two: no command runs that the user did not
// type, no file is written through a link agrl did not make, every input
// is bounded, one writer per output, and a run is what it says. Each case
// is the hostile input, the refusal or result expected, and a canary file
// outside the outputs whose bytes must not change.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "app/experiment/process.h"
#include "app/experiment/slurm.h"
#include "app/live/teleop.h"
#include "app/task/io.h"
#include "app/task/recording.h"
#include "app/task/run_config.h"
#include "base/atomic_file.h"
#include "base/printable.h"
#include "base/read_file.h"
#include "fsa/automaton.h"
#include "fsa/parse.h"
#include "fsa/robustness.h"
#include "tests/support/hostile.h"
#include "tests/support/run.h"

namespace agrl {
namespace {

namespace fs = std::filesystem;
using task::InputError;

using testing::Agrl;
using testing::Canary;
using testing::HostileNames;
using testing::RunResult;
using testing::Src;

void Write(const fs::path& p, const std::string& text) { testing::WriteText(p.string(), text); }
std::string Slurp(const fs::path& p) { return testing::Slurp(p.string()); }

bool Pwned(const fs::path& dir) { return testing::Pwned(dir.string()); }

RunResult AgrlIn(const fs::path& dir, std::vector<std::string> args) {
  return testing::AgrlIn(dir.string(), std::move(args));
}

// --- processes without a shell --------------------------------------------

TEST(Process, ArgumentsReachTheProgramAsTheyAre) {
  const fs::path dir = testing::TempDir();
  for (const std::string& name : HostileNames()) {
    experiment::ProcessSpec spec;
    spec.argv = {"printf", "%s", name};
    spec.cwd = dir.string();
    spec.capture = true;
    std::string out;
    ASSERT_TRUE(experiment::RunProcess(spec, &out).ok());
    EXPECT_EQ(out, name);
  }
  EXPECT_FALSE(Pwned(dir));
}

TEST(Process, SaysWhyAProgramDidNotRunOrHowItEnded) {
  experiment::ProcessSpec missing;
  missing.argv = {"agrl-no-such-program"};
  experiment::ProcessResult r = experiment::RunProcess(missing);
  EXPECT_FALSE(r.started);
  EXPECT_NE(r.error.find("not found on PATH"), std::string::npos) << r.error;
  experiment::ProcessSpec killed;
  killed.argv = {"sh", "-c", "kill -KILL $$"};
  r = experiment::RunProcess(killed);
  EXPECT_TRUE(r.started);
  EXPECT_EQ(r.signal, SIGKILL);
  EXPECT_NE(r.error.find("killed by SIGKILL"), std::string::npos) << r.error;
  experiment::ProcessSpec exit3;
  exit3.argv = {"sh", "-c", "exit 3"};
  r = experiment::RunProcess(exit3);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.error.find("exit 3"), std::string::npos);
}

// --- Slurm -----------------------------------------------------------------

TEST(Slurm, SbatchArgsAreReadAsSbatchReadsThem) {
  // Abbreviations sbatch accepts, and short options with attached values.
  for (const char* bad :
       {"--arr=0-99", "--ar=1", "-a0-99", "-a 0-3", "--dep=afterok:1", "--depend afterok:1",
        "-d afterany:3", "-o/tmp/x.out", "--out=/tmp/x", "--outp=/tmp/x", "--sig=USR1@60", "--requ",
        "--no-req", "-Qa0-3", "--open=truncate", "--wra=ls", "--parsable"}) {
    try {
      experiment::ParseSbatchArgs(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("agrl's to set"), std::string::npos)
          << bad << ": " << e.what();
    }
  }
  // An abbreviation of several options is refused as sbatch refuses it.
  try {
    experiment::ParseSbatchArgs("--n=2");
    ADD_FAILURE() << "--n accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ambiguous"), std::string::npos) << e.what();
  }
  // What a user may set.
  EXPECT_EQ(experiment::ParseSbatchArgs("--part=long -A proj -t 1:00:00 --hold -Q --mem=4G"),
            (std::vector<std::string>{"--part=long", "-A proj", "-t 1:00:00", "--hold", "-Q",
                                      "--mem=4G"}));
  EXPECT_THROW(experiment::ParseSbatchArgs("--comment=a\nb"), InputError);
}

// Control characters in --out or a task file's name cannot be written into
// #SBATCH lines or comments: refused before anything is written.
TEST(Slurm, ControlCharactersInNamesAreRefusedBeforeAnythingIsWritten) {
  const fs::path dir = testing::TempDir();
  Canary canary(dir / "outside");
  fs::create_directories(dir / "tasks");
  const fs::path task = dir / "tasks" / "t\nx.yaml";
  testing::CopyTask1(task.string());
  for (const auto& [out, tasks] :
       std::vector<std::pair<std::string, std::string>>{{(dir / "exp\nrm -rf x").string(), "1"},
                                                        {(dir / "exp\rcr").string(), "1"},
                                                        {(dir / "ok").string(), task.string()}}) {
    RunResult r =
        AgrlIn(dir, {"experiment", "--launcher", "slurm", "--dry-run", "--env", "point", "--tasks",
                     tasks, "--methods", "ours", "--seeds", "1", "--out", out});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("control character"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(fs::symlink_status(out)));
  }
  EXPECT_TRUE(canary.Untouched());
  EXPECT_FALSE(Pwned(dir));
}

// A name with quotes, $(...), backquotes and # in --out and a task file:
// the scripts hold it quoted, bash parses every line as intended, and each
// #SBATCH line is one line.
TEST(Slurm, QuotedNamesStayQuotedInTheScripts) {
  const fs::path dir = testing::TempDir();
  const fs::path task = dir / "q'$(touch PWNED)`touch PWNED` #1.yaml";
  testing::CopyTask1(task.string());
  const fs::path out = dir / "out '$(touch PWNED)` #x";
  RunResult r =
      AgrlIn(dir, {"experiment", "--launcher", "slurm", "--dry-run", "--env", "point", "--tasks",
                   task.string(), "--methods", "ours", "--seeds", "1", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* script : {"runs.sbatch", "aggregate.sbatch"}) {
    const fs::path p = out / "slurm" / script;
    ASSERT_TRUE(fs::exists(p)) << p;
    // bash -n: the script parses; nothing is run.
    RunResult syntax = testing::Run({"bash", "-n", p.string()});
    EXPECT_EQ(syntax.exit_code, 0) << syntax.err;
    std::istringstream lines(Slurp(p));
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("#SBATCH --output=", 0) == 0) {
        EXPECT_NE(line.find("slurm/logs"), std::string::npos) << line;
      }
    }
  }
  EXPECT_FALSE(Pwned(dir));
}

// --- inputs: regular files, bounded ------------------------------------------

TEST(Inputs, OnlyARegularFileIsReadAndTheReasonIsTheRealOne) {
  const fs::path dir = testing::TempDir();
  std::string text;
  EXPECT_NE(base::ReadRegularFile("/dev/zero", &text).find("character device"), std::string::npos);
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(base::ReadRegularFile(fifo, &text).find("FIFO"), std::string::npos);  // no hang
  EXPECT_NE(base::ReadRegularFile(dir.string(), &text).find("directory"), std::string::npos);
  EXPECT_NE(base::ReadRegularFile((dir / "none").string(), &text).find("No such file"),
            std::string::npos);
  fs::create_symlink(dir / "loop_b", dir / "loop_a");
  fs::create_symlink(dir / "loop_a", dir / "loop_b");
  EXPECT_NE(base::ReadRegularFile((dir / "loop_a").string(), &text)
                .find("Too many levels of symbolic links"),
            std::string::npos);
  Write(dir / "big", std::string(5000, 'x'));
  const std::string why = base::ReadRegularFile((dir / "big").string(), &text, 4096);
  EXPECT_NE(why.find("larger than agrl reads (4 KiB"), std::string::npos) << why;
  EXPECT_EQ(base::ReadRegularFile((dir / "big").string(), &text), "");
  EXPECT_EQ(text.size(), 5000u);
  // Names in messages are printable.
  EXPECT_NE(base::ReadRegularFile((dir / "a\x1b[2Jb").string(), &text).find("a\\x1b[2Jb"),
            std::string::npos);
}

// /dev/zero and a FIFO as each kind of input: refused at once, by name.
TEST(Inputs, DevicesAndFifosAsEveryInputAreRefused) {
  const fs::path dir = testing::TempDir();
  const fs::path fifo = dir / "fifo.yaml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& bad : {std::string("/dev/zero"), fifo.string()}) {
    Write(dir / "scene_task.yaml", "scene: " + bad + "\nformula: F red\n");
    Write(dir / "keys.keys", "0 w\n");
    const std::vector<std::vector<std::string>> commands = {
        {"fsa", "F red", "--predicates", bad},
        {"robustness", "F (dist_red < 0.05)", "--trace", bad},
        {"train", "--task", bad, "--env", "point", "--out", (dir / "r1").string()},
        {"teleop", "--task", Src("assets/tasks/task1.yaml"), "--env", "point", "--keys", bad,
         "--out", (dir / "d1.h5").string()},
        {"demos", "info", bad},
    };
    for (const auto& args : commands) {
      RunResult r = Agrl(args);
      EXPECT_EQ(r.exit_code, 2) << args[0] << " " << bad << ": " << r.err;
      EXPECT_TRUE(r.err.find("character device") != std::string::npos ||
                  r.err.find("FIFO") != std::string::npos ||
                  r.err.find("not a regular file") != std::string::npos)
          << args[0] << " " << bad << ": " << r.err;
    }
  }
}

TEST(Inputs, SceneNumbersHaveRanges) {
  const fs::path dir = testing::TempDir();
  const std::string arm = "robot:\n  urdf: " + Src("assets/robots/baxter_arm/baxter_arm.urdf") +
                          "\n  tip: gripper_tip\n  joints: [s0, s1, e0, e1, w0, w1, w2]\n";
  const std::string regions =
      "regions:\n  - {name: red, shape: disk, radius: 0.05, at: [0.7, 0.1]}\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {arm + "  solver_iterations: 1000000000\n" + regions, "expected 1 to 1000"},
      {arm + "  physics_hz: 1e9\n" + regions, "expected 1 to 10000 Hz"},
      {arm + "  physics_hz: 1e-6\n" + regions, "expected 1 to 10000 Hz"},
      {arm + "control_hz: 1e9\n" + regions, "expected 1 to 1000 Hz"},
      {arm + "  physics_hz: 100\ncontrol_hz: 200\n" + regions, "above robot.physics_hz"},
      {arm + "  max_joint_velocity: nan\n" + regions, "finite number"},
      {"robot: {type: point}\nregions:\n  - {name: dist_p, at: [0.5, 0]}\n  - {name: p_x, at: "
       "[0.6, 0]}\n",
       "makes the feature 'dist_p_x'"},
      {"robot: {type: point}\nregions:\n  - {name: red, at: [0.5, 0]}\nregions: []\n",
       "duplicate key 'regions' (first at line 2, column 1)"},
      {"robot: {type: point}\nregions:\n  - {name: red, at: [0.5, 0]}\n---\nrobot: {}\n",
       "a second YAML document"},
  };
  for (const auto& [scene, expected] : cases) {
    Write(dir / "s.yaml", scene);
    Write(dir / "t.yaml", "scene: s.yaml\nformula: F red\n");
    RunResult r =
        Agrl({"render", "--task", (dir / "t.yaml").string(), "--out", (dir / "f.png").string()});
    EXPECT_EQ(r.exit_code, 2) << scene;
    EXPECT_NE(r.err.find(expected), std::string::npos) << scene << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir / "f.png"));
  }
}

TEST(Inputs, UrdfMassesAndMeshesAreChecked) {
  const fs::path dir = testing::TempDir();
  auto urdf = [&](const std::string& mass, const std::string& mesh) {
    return "<robot name='r'><link name='base'/><link name='l1'><inertial><mass value='" + mass +
           "'/><inertia ixx='0.01' iyy='0.01' izz='0.01' ixy='0' ixz='0' iyz='0'/></inertial>" +
           (mesh.empty()
                ? ""
                : "<visual><geometry><mesh filename='" + mesh + "'/></geometry></visual>") +
           "</link><link name='tip'/><joint name='j' type='revolute'><parent link='base'/>"
           "<child link='l1'/><axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' "
           "velocity='1'/></joint><joint name='t' type='fixed'><parent link='l1'/><child "
           "link='tip'/><origin xyz='0.3 0 0'/></joint></robot>";
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {urdf("-1", ""), "is not a finite number >= 0"},
      {urdf("nan", ""), "mass [nan] is not a float"},
      {urdf("1", "package://p/../../etc/passwd"), "climbs out of its package directory"},
      {urdf("1", dir.string()), "it is a directory"},
  };
  for (const auto& [text, expected] : cases) {
    Write(dir / "r.urdf", text);
    Write(dir / "s.yaml",
          "robot: {urdf: r.urdf, tip: tip, joints: [j], package_paths: [.]}\n"
          "table: {size: [1, 1], center: [0, 0]}\n"
          "regions:\n  - {name: red, shape: disk, radius: 0.05, at: [0.2, 0.0]}\n");
    Write(dir / "t.yaml", "scene: s.yaml\nformula: F red\n");
    RunResult r =
        Agrl({"render", "--task", (dir / "t.yaml").string(), "--out", (dir / "f.png").string()});
    EXPECT_EQ(r.exit_code, 2) << text;
    EXPECT_NE(r.err.find(expected), std::string::npos) << text << "\n" << r.err;
  }
}

TEST(Inputs, KeyLogNumbersHaveRanges) {
  const fs::path dir = testing::TempDir();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"9000000000000000000 w\n",
       "the control step 9000000000000000000 is out of range: expected 0 to 10000000"},
      {"# max-steps 2000000000\n0 w\n",
       "# max-steps 2000000000 is out of range: expected 1 to 100000"},
      {"# jog nan\n0 w\n", "expected a jog speed from 0.02 to 1"},
      {"# seed -5\n0 w\n", "# seed '-5' is out of range"},
      {"1e20 w\n", "'1e20' is out of range"},
      {"1.5 w\n", "'1.5' is not a whole number"},
      {"0 " + std::string(100000, 'k') + "\n", "(100000 bytes)"},
      {"0 w\x1b[2J\n", "w\\x1b[2J"},
  };
  for (const auto& [log, expected] : cases) {
    Write(dir / "log.keys", log);
    live::KeyLogHeader header;
    try {
      live::ReadKeyLog((dir / "log.keys").string(), &header);
      ADD_FAILURE() << log.substr(0, 60) << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
      EXPECT_LT(std::string(e.what()).size(), 1000u);
    }
  }
}

TEST(Inputs, CommandLineCountsSayTheirRange) {
  const fs::path dir = testing::TempDir();
  RunResult r = Agrl({"train", "--task", Src("assets/tasks/task1.yaml"), "--env", "point",
                      "--num-demos", "1000000000", "--out", (dir / "run").string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("1000000000 is out of range: expected 1 to 100000"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "run"));
  r = Agrl({"eval", (dir / "run").string(), "--episodes", "1e20"});
  EXPECT_NE(r.err.find("1e20 is out of range"), std::string::npos) << r.err;
  r = Agrl({"eval", (dir / "run").string(), "--episodes", "-5"});
  EXPECT_NE(r.err.find("-5 is out of range: expected 1 to 100000"), std::string::npos) << r.err;
}

// A malformed stream on which yaml-cpp's LoadAll reports documents for ever
// (found by the input fuzz driver: 23 GB before the kernel killed it) is
// refused at once.
TEST(Inputs, AYamlStreamOfEndlessDocumentsIsRefused) {
  const std::string file = Src("tests/cli/input_fuzz_corpus/yaml_endless_documents.yaml");
  const fs::path dir = testing::TempDir();
  RunResult r = Agrl({"render", "--task", file, "--out", (dir / "f.png").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("a second YAML document"), std::string::npos) << r.err;
}

TEST(Inputs, StrictYamlNamesBothPlaces) {
  const fs::path dir = testing::TempDir();
  Write(dir / "t.yaml", "formula: F red\nenv: point\nformula: F green\n");
  RunResult r =
      Agrl({"render", "--task", (dir / "t.yaml").string(), "--out", (dir / "f.png").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("t.yaml:3:1: error: duplicate key 'formula' (first at line 1, column 1)"),
            std::string::npos)
      << r.err;
  Write(dir / "t.yaml", "formula: F red\n---\nformula: F green\n");
  r = Agrl({"render", "--task", (dir / "t.yaml").string(), "--out", (dir / "f.png").string()});
  EXPECT_NE(r.err.find("a second YAML document"), std::string::npos) << r.err;
}

// --- writes: never through a link ---------------------------------------------

TEST(Links, APlantedTemporaryIsRefusedAndItsTargetUntouched) {
  const fs::path dir = testing::TempDir();
  Canary canary(dir / "outside");
  const fs::path target = dir / "out.yaml";
  fs::create_symlink(canary.path(), dir / ("out.yaml.tmp." + std::to_string(getpid())));
  try {
    base::WriteFileBytes(target.string(), "x", 1);
    ADD_FAILURE() << "written through a planted link";
  } catch (const base::WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("is a symbolic link"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(canary.Untouched());
  EXPECT_FALSE(fs::exists(target));
  // A link at the output itself is replaced, not followed.
  fs::remove(dir / ("out.yaml.tmp." + std::to_string(getpid())));
  fs::create_symlink(canary.path(), target);
  base::WriteFileBytes(target.string(), "x", 1);
  EXPECT_TRUE(canary.Untouched());
  EXPECT_FALSE(fs::is_symlink(target));
  EXPECT_EQ(Slurp(target), "x");
}

TEST(Links, ALockIsTakenOnlyOnAFileAgrlMade) {
  const fs::path dir = testing::TempDir();
  Canary canary(dir / "outside");
  fs::create_symlink(canary.path(), dir / ".lock");
  try {
    task::TakeOutputLock((dir / ".lock").string(), "a run");
    ADD_FAILURE() << "locked through a link";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a symbolic link"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(canary.Untouched());
}

// Links planted at the paths a run, an experiment and a demo file create.
TEST(Links, PlantedLinksInARunAndAnExperimentAreNeverFollowed) {
  const fs::path dir = testing::TempDir();
  Canary canary(dir / "outside");
  const std::string task = Src("assets/tasks/task1.yaml");
  // The run's lock, its checkpoints and videos directories.
  for (const char* planted : {".lock", "checkpoints", "videos"}) {
    const fs::path run = dir / ("run_" + std::string(planted + (planted[0] == '.')));
    fs::create_directories(run);
    fs::create_symlink(planted[0] == '.' ? canary.path() : canary.path().parent_path(),
                       run / planted);
    RunResult r =
        Agrl({"train", "--task", task, "--env", "point", "--steps", "500", "--out", run.string()});
    EXPECT_EQ(r.exit_code, 2) << planted << ": " << r.err;
    EXPECT_NE(r.err.find("symbolic link"), std::string::npos) << planted << ": " << r.err;
  }
  // An experiment's figures directory.
  const fs::path exp = dir / "exp";
  fs::create_directories(exp);
  Write(exp / "experiment.yaml", "preset: quick\n");
  fs::create_symlink(canary.path().parent_path(), exp / "figures");
  RunResult r = Agrl({"experiment", "--env", "point", "--tasks", "1", "--methods", "ours",
                      "--seeds", "1", "--steps", "500", "--out", exp.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("symbolic link"), std::string::npos) << r.err;
  // A demo file's key log name taken by a dangling link: another name is chosen.
  fs::create_symlink(dir / "outside" / "victim.keys", dir / "demo.keys");
  EXPECT_EQ(live::KeyLogPathFor((dir / "demo.h5").string()), (dir / "demo-2.keys").string());
  EXPECT_FALSE(fs::exists(dir / "outside" / "victim.keys"));
  EXPECT_TRUE(canary.Untouched());
}

// --- one writer -----------------------------------------------------------------

// Teleop takes its output's lock: a second writer on the same --out is refused.
TEST(OneWriter, TeleopRefusesAnOutputAnotherProcessWrites) {
  const fs::path dir = testing::TempDir();
  const fs::path out = dir / "demos.h5";
  const int fd = open((out.string() + ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  ASSERT_EQ(write(fd, "4242", 4), 4);
  Write(dir / "log.keys", "0 w\n3 space\n4 enter\n5 q\n");
  for (bool append : {false, true}) {
    std::vector<std::string> args = {"teleop",    "--task", Src("assets/tasks/task1.yaml"), "--env",
                                     "point",     "--keys", (dir / "log.keys").string(),    "--out",
                                     out.string()};
    if (append) args.push_back("--append");
    RunResult r = Agrl(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("another agrl process (pid 4242) is writing"), std::string::npos) << r.err;
  }
  close(fd);
  EXPECT_FALSE(fs::exists(out));
}

// --append: a byte-identical copy of the task and scene elsewhere is the
// same task; edited predicates are not.
TEST(OneWriter, AppendJudgesTheTaskByContentNotByPlace) {
  const fs::path dir = testing::TempDir();
  for (const char* copy : {"a", "b", "c"}) {
    fs::create_directories(dir / copy / "tasks");
    fs::create_directories(dir / copy / "scenes");
    fs::create_directories(dir / copy / "robots");
    fs::copy_file(Src("assets/tasks/task1.yaml"), dir / copy / "tasks" / "task1.yaml");
    fs::copy_file(Src("assets/scenes/paper.yaml"), dir / copy / "scenes" / "paper.yaml");
    fs::copy(Src("assets/robots/baxter_arm"), dir / copy / "robots" / "baxter_arm",
             fs::copy_options::recursive);
  }
  {
    const fs::path t = dir / "c" / "tasks" / "task1.yaml";
    std::string text = Slurp(t);
    const std::string red = "red: \"dist_red < 0.05\"";
    text.replace(text.find(red), red.size(), "red: \"dist_red < 0.06\"");
    Write(t, text);
  }
  // Keys that keep one demonstration, satisfied or not (Enter twice).
  Write(dir / "log.keys", "# seed 4\n0 w\n10 enter\n10 enter\n11 q\n");
  auto teleop = [&](const char* copy, bool append) {
    std::vector<std::string> args = {"teleop",
                                     "--task",
                                     (dir / copy / "tasks" / "task1.yaml").string(),
                                     "--env",
                                     "point",
                                     "--keys",
                                     (dir / "log.keys").string(),
                                     "--out",
                                     (dir / "demos.h5").string()};
    if (append) args.push_back("--append");
    return Agrl(args);
  };
  RunResult first = teleop("a", false);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_TRUE(fs::exists(dir / "demos.h5")) << first.out << first.err;
  RunResult moved = teleop("b", true);
  EXPECT_EQ(moved.exit_code, 0) << moved.err;
  RunResult edited = teleop("c", true);
  EXPECT_EQ(edited.exit_code, 2) << edited.err;
  EXPECT_NE(edited.err.find("other predicates"), std::string::npos) << edited.err;
}

// An experiment's --out that holds someone else's files is not written into.
TEST(OneWriter, AnExperimentRefusesADirectoryThatIsNotAnExperiment) {
  const fs::path dir = testing::TempDir();
  Write(dir / "report.md", "my own notes\n");
  RunResult r = Agrl({"experiment", "--env", "point", "--tasks", "1", "--methods", "ours",
                      "--seeds", "1", "--steps", "500", "--out", dir.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("is not an agrl experiment"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(dir / "report.md"), "my own notes\n");
  EXPECT_FALSE(fs::exists(dir / "runs"));
}

// --- memory linear in an episode's length ---------------------------------------

long MaxRssKb() {
  struct rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

// Annotating a 5,000-step episode (what replay, filmstrips and videos do)
// takes memory linear in its length: the window table it used to build held
// |phi| n^2 doubles (1.6 GB here; 4 GB at 10,000 steps).
TEST(Memory, AnnotatingALongEpisodeIsLinearInItsLength) {
  fsa::ParseResult parsed = fsa::Parse("F (a > 0 & F (b > 0 & F (c > 0)))");
  ASSERT_TRUE(parsed.ok());
  const fsa::Automaton automaton = fsa::Automaton::Build(parsed.formula);
  const std::vector<std::string> names = {"a", "b", "c"};
  const int n = 5000;
  Eigen::MatrixXd features(n, 3);
  for (int t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) features(t, k) = std::sin(0.001 * t * (k + 1) + k) - 0.9;
  const long before = MaxRssKb();
  const std::vector<media::StepInfo> run =
      task::AnnotateEpisode(automaton, parsed.formula, names, features);
  const long grown_mb = (MaxRssKb() - before) / 1024;
  EXPECT_LT(grown_mb, 600) << "annotating " << n << " steps took " << grown_mb << " MB more";
  ASSERT_EQ(run.size(), static_cast<size_t>(n));
  // Each step's robustness so far is that of its prefix, and the live
  // views' last step is the episode's.
  fsa::RobustnessEvaluator rob(parsed.formula, names);
  for (int t : {0, 1, 777, n / 2, n - 1})
    EXPECT_EQ(run[static_cast<size_t>(t)].robustness,
              rob.Robustness(fsa::Trace(names, Eigen::MatrixXd(features.topRows(t + 1)))))
        << t;
  const media::StepInfo last = task::AnnotateLastStep(automaton, parsed.formula, names, features);
  EXPECT_EQ(last.q, run.back().q);
  EXPECT_EQ(last.robustness, run.back().robustness);
  EXPECT_EQ(last.atom_rho, run.back().atom_rho);
}

// --- printing names -------------------------------------------------------------

TEST(Printable, ControlCharactersAreEscapesAndLongValuesAreCut) {
  EXPECT_EQ(base::Printable("a\nb\tc\x1b[31m\0d"), "a\\nb\\tc\\x1b[31m");
  EXPECT_EQ(base::Printable(std::string("a\0b", 3)), "a\\0b");
  EXPECT_EQ(base::Printable("n\xc3\xa9 \xe2\x9c\x93"), "n\xc3\xa9 \xe2\x9c\x93");  // UTF-8 kept
  EXPECT_EQ(base::Printable("\xff\xc2\x85"), "\\xff\\xc2\\x85");  // not UTF-8; a C1 control
  EXPECT_EQ(base::Printable(std::string(1000, 'x'), 10), "xxxxxxxxxx... (1000 bytes)");
  EXPECT_TRUE(base::HasControl("a\x7f"));
  EXPECT_FALSE(base::HasControl("a b #'\"$"));
}

// What agrl writes as YAML is the emitter's: every hostile name is one line
// that reads back as itself.
TEST(Printable, YamlThatAgrlWritesReadsBackAsWritten) {
  for (const std::string& s : HostileNames()) {
    task::RunIdentity id;
    id.task_path = s;
    id.demos = s;
    id.formula = "F " + s;
    const std::string y = task::ConfigYaml(id, task::RunConfig());
    const YAML::Node back = YAML::Load(y);
    EXPECT_EQ(back["task"].as<std::string>(), s) << y;
    EXPECT_EQ(back["demos"].as<std::string>(), s) << y;
    EXPECT_EQ(back["formula"].as<std::string>(), "F " + s) << y;
    EXPECT_TRUE(task::ConfigDifferences(y, y).empty());
    id.task_path += "x";
    EXPECT_EQ(task::ConfigDifferences(y, task::ConfigYaml(id, task::RunConfig())).size(), 1u) << y;
  }
}

}  // namespace
}  // namespace agrl
