// End-to-end tests of `agrl fsa` and `agrl robustness`: outputs, exit codes,
// and the located messages for bad input; the front binary, which runs them
// without loading physics, rendering, video or HDF5, and hands every other
// command to agrl-full.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run.h"

namespace agrl::testing {
namespace {

namespace fs = std::filesystem;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = TempDir(); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& content) {
    std::string p = dir_ + "/" + name;
    std::ofstream(p) << content;
    return p;
  }
  RunResult Agrl(std::vector<std::string> args) {
    args.insert(args.begin(), AgrlBinary());
    return agrl::testing::Run(args);
  }
  std::string dir_;
};

const char* kPredicates =
    "predicates:\n"
    "  red: \"dist_red < 0.05\"\n"
    "  green: \"dist_green < 0.05\"\n"
    "  blue: dist_blue < 0.05\n";

// --task takes a path or the name of one of agrl's tasks, as the Python
// module does; a name that is neither lists them. A file of that name in
// the working directory wins over agrl's own.
TEST_F(Cli, TaskNamesResolveToAgrlsTasks) {
  RunResult r = Agrl({"rollout", "--task", "task2", "--env", "point", "--csv", dir_ + "/r.csv"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ + "/r.csv"));
  r = Agrl({"rollout", "--task", "no_such_task", "--csv", dir_ + "/n.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: task file 'no_such_task' not found (a path, or one of agrl's "
                       "tasks: "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("task1, task2"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ + "/n.csv"));
  Write("task1", "formula: F nothing_here\nenv: point\n");
  r = AgrlIn(dir_, {"rollout", "--task", "task1", "--csv", "h.csv"});
  EXPECT_EQ(r.exit_code, 2);  // the local file, whose formula names no region
  EXPECT_NE(r.err.find("nothing_here"), std::string::npos) << r.err;
}

TEST_F(Cli, FsaTableAndJson) {
  RunResult r = Agrl({"fsa", "F (red & F (green & F blue))"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("states   4: q0 (initial) q1 q2 qf (final)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("q0    q1    red & !green"), std::string::npos) << r.out;
  r = Agrl({"fsa", "F a & F b", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"reward_guards\": {\"q0\": \"a | b\", \"q1\": \"b\", \"q2\": \"a\", "
                       "\"qf\": \"false\"}"),
            std::string::npos)
      << r.out;
}

TEST_F(Cli, FsaWritesDotAtomically) {
  std::string dot = dir_ + "/a.dot";
  RunResult r = Agrl({"fsa", "!a U b", "--dot", dot});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dot);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("digraph automaton"), std::string::npos);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);  // no temporary left behind
  r = Agrl({"fsa", "F a", "--dot", dir_ + "/missing/a.dot"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot write " + dir_ + "/missing/a.dot: directory"), std::string::npos)
      << r.err;
}

TEST_F(Cli, FormulaErrorsExitTwoWithCarets) {
  RunResult r = Agrl({"fsa", "F a &"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "formula:1:6: error: expected a formula after '&', found end of input\n"
            "F a &\n"
            "     ^\n");
  EXPECT_TRUE(r.out.empty());
  r = Agrl({"fsa", "G red"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("outside the co-safe fragment"), std::string::npos);
  r = Agrl({"fsa", "F purple", "--predicates", Write("p.yaml", kPredicates)});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown predicate 'purple' (defined: red green blue)"), std::string::npos)
      << r.err;
  r = Agrl({"fsa"});
  EXPECT_EQ(r.exit_code, 2);
  r = Agrl({"fsa", "F a", "--no-such-flag"});
  EXPECT_EQ(r.exit_code, 2);
  r = Agrl({"fsa", "--help"});
  EXPECT_EQ(r.exit_code, 0);
}

TEST_F(Cli, RobustnessJson) {
  std::string preds = Write("p.yaml", kPredicates);
  std::string csv = Write("t.csv",
                          "dist_red,dist_green,dist_blue\n"
                          "0.5,0.5,0.5\n"
                          "0.01,0.4,0.4\n"
                          "0.3,0.02,0.3\n"
                          "0.3,0.3,0.04\n");
  RunResult r = Agrl({"robustness", "F (red & F (green & F blue))", "--trace", csv, "--predicates",
                      preds, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            "{\"robustness\": 0.010000000000000002, \"satisfied\": true, \"accepted\": true, "
            "\"steps_to_accept\": 3}\n");
  r = Agrl({"robustness", "F (blue & F red)", "--trace", csv, "--predicates", preds, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"satisfied\": false, \"accepted\": false, \"steps_to_accept\": null"),
            std::string::npos)
      << r.out;
  r = Agrl({"robustness", "X X X X X true", "--trace", csv, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"robustness\": \"-inf\""), std::string::npos) << r.out;
}

TEST_F(Cli, RobustnessInputErrors) {
  std::string preds = Write("p.yaml", kPredicates);
  std::string bad_fields = Write("f.csv", "dist_red,dist_green,dist_blue\n1,2,3\n1,2\n");
  RunResult r = Agrl({"robustness", "F red", "--trace", bad_fields, "--predicates", preds});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, bad_fields + ":3: error: expected 3 fields (one per header name), found 2\n");
  std::string bad_num = Write("n.csv", "dist_red,dist_green,dist_blue\n1,2,3\n1,abc,3\n");
  r = Agrl({"robustness", "F red", "--trace", bad_num, "--predicates", preds});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, bad_num + ":3: error: field 2 ('dist_green') is 'abc', expected a number\n");
  std::string other = Write("o.csv", "x,y\n1,2\n");
  r = Agrl({"robustness", "F red", "--trace", other, "--predicates", preds});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(preds + ":2:9: error: unknown feature 'dist_red' (available: x y)"),
            std::string::npos)
      << r.err;
  r = Agrl({"robustness", "F z > 1", "--trace", other});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("formula:1:3: error: unknown feature 'z' (available: x y)"),
            std::string::npos)
      << r.err;
  std::string bad_pred = Write("bp.yaml", "predicates:\n  red: \"dist_red <\"\n");
  r = Agrl({"robustness", "F red", "--trace", other, "--predicates", bad_pred});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, bad_pred +
                       ":2:19: error: expected an expression after '<', found end of input\n"
                       "dist_red <\n"
                       "          ^\n");
  std::string bad_yaml = Write("by.yaml", "predicates: {red: [\n");
  r = Agrl({"robustness", "F red", "--trace", other, "--predicates", bad_yaml});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad_yaml + ":"), std::string::npos) << r.err;
  r = Agrl({"robustness", "F red", "--trace", dir_ + "/none.csv", "--predicates", preds});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot read " + dir_ + "/none.csv"), std::string::npos);
  r = Agrl({"robustness", "F red", "--trace", Write("e.csv", ""), "--predicates", preds});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("the file is empty"), std::string::npos);
}

// The shared libraries a run of `args` loads, as ld.so reports them
// (LD_DEBUG=libs: "calling init: PATH" once per library).
std::vector<std::string> LoadedLibraries(const std::vector<std::string>& args, RunResult* r) {
  std::vector<std::string> cmd = {"env", "LD_DEBUG=libs"};
  cmd.insert(cmd.end(), args.begin(), args.end());
  *r = Run(cmd);
  std::vector<std::string> libs;
  std::istringstream in(r->err);
  for (std::string line; std::getline(in, line);) {
    size_t at = line.find("calling init: ");
    if (at != std::string::npos) libs.push_back(line.substr(at + 14));
  }
  return libs;
}

std::string FullBinary() { return fs::path(AgrlBinary()).parent_path() / "agrl-full"; }

// `agrl fsa`, `agrl robustness` and `agrl --help` load a handful of
// libraries, none of the heavy ones; agrl-full, today's monolith, loads them
// all (so the check can fail: it sees them there).
TEST_F(Cli, TheFrontLoadsNoPhysicsRenderingVideoOrHdf5) {
  const std::string trace = Write("t.csv", "dist_red\n0.2\n0.01\n");
  const std::vector<std::vector<std::string>> light = {
      {AgrlBinary(), "fsa", "F (red & F (green & F blue))"},
      {AgrlBinary(), "robustness", "F red", "--trace", trace, "--predicates",
       Write("p.yaml", kPredicates)},
      {AgrlBinary(), "--help"},
  };
  const char* heavy[] = {"libBullet", "libopencv", "libOSMesa", "libhdf5",
                         "libassimp", "libgvc",    "libchafa"};
  for (const auto& args : light) {
    RunResult r;
    std::vector<std::string> libs = LoadedLibraries(args, &r);
    EXPECT_EQ(r.exit_code, 0) << args[1] << ": " << r.err.substr(r.err.size() - 300);
    EXPECT_FALSE(libs.empty()) << "LD_DEBUG said nothing";
    EXPECT_LE(libs.size(), 12u) << args[1];
    for (const std::string& lib : libs)
      for (const char* h : heavy)
        EXPECT_EQ(lib.find(h), std::string::npos) << args[1] << ": " << lib;
  }
  RunResult r;
  std::vector<std::string> full = LoadedLibraries({FullBinary(), "fsa", "F red"}, &r);
  EXPECT_EQ(r.exit_code, 0);
  bool bullet = false;
  for (const std::string& lib : full) bullet = bullet || lib.find("libBullet") != std::string::npos;
  EXPECT_TRUE(bullet) << "agrl-full loads Bullet";
  EXPECT_GT(full.size(), 50u);
}

// agrl-full loads the video and image codecs (a plugin: OpenCV's videoio
// and imgcodecs, FFmpeg, GStreamer) only when a command writes or reads a
// video or an image; a plugin that cannot be loaded is an error that says
// which file and why.
TEST_F(Cli, TheCodecsLoadOnlyForVideosAndImages) {
  const char* codecs[] = {"libagrl_codecs", "libopencv_videoio", "libopencv_imgcodecs",
                          "libavcodec"};
  auto loads = [&](const std::vector<std::string>& args, const char* lib) {
    RunResult r;
    std::vector<std::string> libs = LoadedLibraries(args, &r);
    EXPECT_EQ(r.exit_code, 0) << args[1] << ": " << r.err.substr(r.err.size() - 300);
    for (const std::string& l : libs)
      if (l.find(lib) != std::string::npos) return true;
    return false;
  };
  const std::string task = Src("assets/tasks/task1.yaml");
  for (const char* lib : codecs)
    EXPECT_FALSE(loads({FullBinary(), "train", "--show-preset", "fast"}, lib)) << lib;
  for (const char* lib : codecs)
    EXPECT_TRUE(loads({AgrlBinary(), "render", "--task", task, "--out", dir_ + "/f.png"}, lib))
        << lib;
  RunResult r = agrl::testing::Run({"env", "AGRL_CODECS=" + dir_ + "/none.so", AgrlBinary(),
                                    "render", "--task", task, "--out", dir_ + "/g.png"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("error: cannot load the video and image codecs " + dir_ + "/none.so: ", 0),
            0u)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ + "/g.png"));
}

// The front's --help lists every command of agrl-full, with the same words;
// the commands it hands over behave as agrl-full's own (their help, their
// errors, their exit codes); --png is drawn by agrl-full.
TEST_F(Cli, TheFrontHandsTheOtherCommandsToAgrlFull) {
  auto both = [&](std::vector<std::string> args) {
    args.insert(args.begin(), AgrlBinary());
    RunResult front = agrl::testing::Run(args);
    args[0] = FullBinary();
    RunResult full = agrl::testing::Run(args);
    // The usage line names argv[0]: the same program name in both.
    auto same = [&](std::string s) {
      for (size_t at; (at = s.find(FullBinary())) != std::string::npos;)
        s.replace(at, FullBinary().size(), AgrlBinary());
      return s;
    };
    EXPECT_EQ(front.exit_code, full.exit_code) << args[1];
    EXPECT_EQ(front.out, same(full.out)) << args[1];
    EXPECT_EQ(front.err, same(full.err)) << args[1];
    return front;
  };
  RunResult help = both({"--help"});
  for (const char* c : {"fsa", "robustness", "demos", "rollout", "replay", "filmstrip", "render",
                        "train", "eval", "teleop", "watch", "experiment", "plot"})
    EXPECT_NE(help.out.find(std::string("\n  ") + c + " "), std::string::npos) << c;
  both({"--version"});
  EXPECT_NE(both({"train", "--help"}).out.find("--preset"), std::string::npos);
  EXPECT_EQ(both({"demos", "info", dir_ + "/none.h5"}).exit_code, 2);
  EXPECT_EQ(both({"tarin"}).exit_code, 2);
  EXPECT_EQ(both({}).exit_code, 2);
  EXPECT_EQ(both({"fsa", "F (red &"}).exit_code, 2);
  for (const char* png : {"--png", "--png="}) {
    std::vector<std::string> args = {AgrlBinary(), "fsa", "F red"};
    const std::string out = dir_ + "/a.png";
    if (std::string(png) == "--png") {
      args.insert(args.end(), {png, out});
    } else {
      args.push_back(png + out);
    }
    RunResult r = agrl::testing::Run(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(Slurp(out).substr(1, 3), "PNG") << png;
    fs::remove(out);
  }
}

// A front without agrl-full beside it (or in ../libexec/agrl) still runs
// the formula commands, and says what it looked for when asked for more.
TEST_F(Cli, AFrontWithoutAgrlFullSaysWhereItLooked) {
  const std::string alone = dir_ + "/bin/agrl";
  fs::create_directories(dir_ + "/bin");
  fs::copy_file(AgrlBinary(), alone);
  RunResult r = agrl::testing::Run({alone, "fsa", "F red"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = agrl::testing::Run({alone, "train", "--help"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "agrl: error: cannot start agrl-full, which runs 'train' (No such file or "
            "directory); looked for " +
                dir_ + "/bin/agrl-full and " + dir_ +
                "/bin/../libexec/agrl/agrl-full: reinstall agrl\n");
}

}  // namespace
}  // namespace agrl::testing

namespace agrl::app {
namespace {

// Formulas whose automaton cannot be built are refused (exit 2, a message
// with the count), never an abort; so is a NaN rho_max.
TEST(CliLimits, AutomatonLimitsAndRhoMax) {
  auto agrl = [](std::vector<std::string> args) {
    args.insert(args.begin(), testing::AgrlBinary());
    return testing::Run(args);
  };
  std::string many = "F (a0";
  for (int i = 1; i < 70; ++i) many += " | a" + std::to_string(i);
  many += ")";
  testing::RunResult r = agrl({"fsa", many});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("): more than 64 atoms (70)\n"), std::string::npos) << r.err;
  r = agrl({"fsa", "F a & F b & F c", "--max-states", "3"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(
      r.err,
      "error: the automaton of F a & F b & F c has more than 3 states (8 found after exploring 1): "
      "simplify the formula or raise the limit (--max-states)\n");
  std::string big = "F a0";
  for (int i = 1; i < 16; ++i) big += " & F a" + std::to_string(i);
  r = agrl({"fsa", big});  // 65536 states: stopped at the default limit, quickly
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("has more than 10000 states"), std::string::npos) << r.err;
  std::string trace = testing::TempDir() + "/t.csv";
  { std::ofstream(trace) << "x\n1\n"; }
  r = agrl({"robustness", "F x > 0", "--trace", trace, "--rho-max", "nan"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--rho-max: expected a positive number or inf, got 'nan'"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace agrl::app

namespace agrl::app {
namespace {

// The refusals a hostile user found, with their exact text.
TEST(CliMessages, RefusalsNameTheValueAndWhatWasExpected) {
  auto agrl = [](std::vector<std::string> args) {
    args.insert(args.begin(), testing::AgrlBinary());
    return testing::Run(args);
  };
  const std::string task = testing::SourceDir() + "/assets/tasks/task1.yaml";
  const std::string dir = testing::TempDir();
  struct Case {
    std::vector<std::string> args;
    std::string err;  // the first line of stderr
  };
  const std::vector<Case> cases = {
      {{"train", "--task", task, "--steps", "-5", "--out", dir + "/r"},
       "--steps: -5 is out of range: expected 1 to 10000000000"},
      {{"train", "--task", task, "--steps", "abc", "--out", dir + "/r"},
       "--steps: expected a whole number from 1 to 10000000000, got 'abc'"},
      {{"train", "--task", task, "--seed", "-1", "--out", dir + "/r"},
       "--seed: expected a seed: an integer from 0 to 18446744073709551615, got '-1'"},
      {{"train", "--task", task, "--seed", "18446744073709551616", "--out", dir + "/r"},
       "--seed: expected a seed from 0 to 18446744073709551615, got 18446744073709551616"},
      {{"train", "--task", task, "--config", dir + "/none.yaml", "--out", dir + "/r"},
       "cannot read " + dir + "/none.yaml: No such file or directory"},
      {{"train", "--task", task, "--config", dir, "--out", dir + "/r"},
       "cannot read " + dir + ": it is a directory, expected a file"},
      {{"rollout", "--task", dir, "--csv", dir + "/x.csv"},
       dir + ": error: a directory, expected a task file (YAML)"},
      {{"demos", "generate", "--task", task, "--n", "2", "--out", dir},
       "cannot write " + dir + ": it is a directory, expected a file name"},
      {{"fsa", "F (a & \x1b[31m)"}, "formula:1:8: error: unexpected character '\\x1b'"},
  };
  for (const Case& c : cases) {
    testing::RunResult r = agrl(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.err;
    EXPECT_EQ(r.err.substr(0, r.err.find('\n')), c.err);
    EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << "raw escape echoed";
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/r"))
      << "nothing is created before the input is checked";
  // --config values: integers may be written 1e3; out of range is refused at its line.
  {
    std::ofstream(dir + "/c.yaml") << "total_steps: -5\n";
    testing::RunResult r =
        agrl({"train", "--task", task, "--config", dir + "/c.yaml", "--out", dir + "/r"});
    EXPECT_EQ(r.err, dir +
                         "/c.yaml:1:14: error: total_steps: expected an integer from 1 to "
                         "10000000000, got '-5'\n");
    std::ofstream(dir + "/g.yaml") << "gamma: 2\n";
    r = agrl({"train", "--task", task, "--config", dir + "/g.yaml", "--out", dir + "/r"});
    EXPECT_EQ(r.err, dir + "/g.yaml:1:8: error: gamma: expected a number in (0, 1], got '2'\n");
    std::ofstream(dir + "/s.yaml") << "seed: 3\n";
    r = agrl({"train", "--task", task, "--config", dir + "/s.yaml", "--out", dir + "/r"});
    EXPECT_EQ(r.err,
              dir + "/s.yaml:1:1: error: 'seed' cannot be set by --config: the seed is --seed\n");
    std::ofstream(dir + "/f.yaml") << "total_steps: 1.5e3x\n";
    r = agrl({"train", "--task", task, "--config", dir + "/f.yaml", "--out", dir + "/r"});
    EXPECT_EQ(r.err, dir +
                         "/f.yaml:1:14: error: total_steps: expected an integer from 1 to "
                         "10000000000, got '1.5e3x'\n");
  }
  // A UTF-8 byte order mark is not part of a trace's first feature name.
  {
    std::ofstream(dir + "/bom.csv") << "\xEF\xBB\xBFx,y\n1,2\n";
    testing::RunResult r = agrl({"robustness", "F x > 0", "--trace", dir + "/bom.csv", "--json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("\"satisfied\": true"), std::string::npos) << r.out;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace agrl::app
