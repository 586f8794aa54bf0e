// `agrl experiment --launcher slurm` without a cluster: the scripts it
// writes (golden files), --sbatch-args, and its bad input. The real
// cluster's test is tests/slurm/slurm_test.sh.

#include "app/experiment/slurm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "app/task/io.h"
#include "tests/support/run.h"

namespace agrl::testing {
namespace {

namespace fs = std::filesystem;
using task::InputError;

std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = 0; !from.empty() && (at = s.find(from, at)) != std::string::npos;
       at += to.size())
    s.replace(at, from.size(), to);
  return s;
}

class SlurmLauncher : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = fs::weakly_canonical(TempDir()).string(); }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> Experiment(const std::string& out) {
    return {"experiment", "--launcher", "slurm",
            "--env",      "point",      "--tasks",
            "1",          "--methods",  "ours,ours-no-crm",
            "--seeds",    "2",          "--steps",
            "3000",       "--episodes", "5",
            "--out",      out};
  }
  std::string dir_;
};

// The scripts with this machine's paths replaced by @OUT@, @AGRL@, @DATA@.
// The jobs run agrl-full, beside the front binary under test, directly.
std::string Portable(const std::string& script, const std::string& out) {
  std::string s = ReplaceAll(script, out, "@OUT@");
  s = ReplaceAll(s, (fs::canonical(AgrlBinary()).parent_path() / "agrl-full").string(), "@AGRL@");
  const std::string task = "/tasks/task1.yaml";
  size_t at = s.find(task);
  if (at != std::string::npos) {
    size_t begin = s.rfind(' ', at) + 1;
    s = ReplaceAll(s, s.substr(begin, at - begin), "@DATA@");
  }
  return s;
}

TEST_F(SlurmLauncher, ScriptsAreTheGoldenOnes) {
  const std::string out = dir_ + "/exp";
  std::vector<std::string> args = Experiment(out);
  for (const char* w : {"--dry-run", "--sbatch-args", "--partition=long --account proj"})
    args.push_back(w);
  RunResult r = Agrl(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("--dry-run: nothing submitted"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out + "/slurm/submitted.yaml"));
  for (const char* name : {"runs.sbatch", "aggregate.sbatch"}) {
    const std::string got = Portable(Slurp(out + "/slurm/" + name), out);
    const std::string golden = Src(std::string("tests/data/slurm/") + name);
    if (std::getenv("AGRL_UPDATE_GOLDEN")) std::ofstream(golden) << got;
    EXPECT_EQ(got, Slurp(golden)) << name << " differs from " << golden
                                  << " (AGRL_UPDATE_GOLDEN=1 rewrites it)";
  }
  // The ablation's override is in place for its runs; the scripts parse.
  EXPECT_EQ(Slurp(out + "/runs/task1-ours-no-crm-seed4/method.yaml"), "crm: false\n");
  for (const char* name : {"runs.sbatch", "aggregate.sbatch"})
    EXPECT_EQ(agrl::testing::Run({"/bin/bash", "-n", out + "/slurm/" + name}).exit_code, 0) << name;
}

// The CRM ablations flip the preset's choice: ours-crm turns it on (ours,
// with demonstrations on the point world, has it off), ours-no-demo-no-crm
// off; ours itself gets no override.
TEST_F(SlurmLauncher, TheCrmAblationsWriteTheirOverrides) {
  const std::string out = dir_ + "/crm";
  RunResult r = Agrl({"experiment", "--launcher", "slurm", "--env", "point", "--tasks", "1",
                      "--methods", "ours,ours-crm,ours-no-demo-no-crm", "--seeds", "1", "--steps",
                      "3000", "--out", out, "--dry-run"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Slurp(out + "/runs/task1-ours-crm-seed3/method.yaml"), "crm: true\n");
  EXPECT_EQ(Slurp(out + "/runs/task1-ours-no-demo-no-crm-seed3/method.yaml"), "crm: false\n");
  EXPECT_FALSE(fs::exists(out + "/runs/task1-ours-seed3/method.yaml"));
}

// --preset full's ablation with demonstrations flips the fast preset's own
// choice for the world: on the arm (CRM on) ours-no-crm, on the point world
// (CRM off) ours-crm.
TEST_F(SlurmLauncher, TheFullPresetFlipsTheWorldsCrmChoice) {
  for (const char* env : {"arm", "point"}) {
    SCOPED_TRACE(env);
    const std::string out = dir_ + "/full-" + env;
    RunResult r =
        Agrl({"experiment", "--preset", "full", "--launcher", "slurm", "--env", env, "--tasks", "1",
              "--seeds", "1", "--steps", "3000", "--out", out, "--dry-run"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const bool arm = std::string(env) == "arm";
    EXPECT_EQ(fs::exists(out + "/runs/task1-ours-no-crm-seed3"), arm);
    EXPECT_EQ(fs::exists(out + "/runs/task1-ours-crm-seed3"), !arm);
    EXPECT_TRUE(fs::exists(out + "/runs/task1-ours-no-demo-no-crm-seed3"));
  }
}

TEST_F(SlurmLauncher, WithoutSbatchTheMessageNamesThePackage) {
  const std::string out = dir_ + "/exp";
  std::vector<std::string> args = Experiment(out);
  args.insert(args.begin(), {"/usr/bin/env", "PATH=/nonexistent", AgrlBinary()});
  RunResult r = agrl::testing::Run(args);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'sbatch' is not on PATH"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("slurm-client"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "nothing is written when nothing can be submitted";
}

TEST_F(SlurmLauncher, BadInputIsRefusedBeforeAnythingIsWritten) {
  const std::string out = dir_ + "/exp";
  struct Case {
    std::vector<std::string> extra;
    std::string message;
  } cases[] = {
      {{"--dry-run", "--sbatch-args", "--partition='long'"}, "' is not allowed"},
      {{"--dry-run", "--sbatch-args", "--comment=\"a b\""}, "'\"' is not allowed"},
      {{"--dry-run", "--sbatch-args", "long"}, "comes before any option"},
      {{"--dry-run", "--sbatch-args", "--array=0-3"}, "is agrl's to set"},
      {{"--dry-run", "--tasks", dir_ + "/missing.yaml"}, "neither 1, 2 nor a task file"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = Experiment(out);
    for (size_t i = 0; i < c.extra.size(); ++i) {
      auto given = std::find(args.begin(), args.end(), c.extra[i]);
      if (given != args.end() && i + 1 < c.extra.size() && c.extra[i] == "--tasks")
        *(given + 1) = c.extra[++i];  // instead of the default's
      else
        args.push_back(c.extra[i]);
    }
    RunResult r = Agrl(args);
    EXPECT_EQ(r.exit_code, 2) << c.message;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.message;
  }
  // An output directory that cannot be made.
  std::vector<std::string> args = Experiment("/proc/agrl-experiment");
  args.push_back("--dry-run");
  RunResult r = Agrl(args);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot create /proc/agrl-experiment"), std::string::npos) << r.err;
  // Slurm's options without Slurm.
  for (const char* flag : {"--dry-run", "--sbatch-args=--partition=x"}) {
    RunResult l = Agrl({"experiment", "--env", "point", "--out", out, flag});
    EXPECT_EQ(l.exit_code, 2) << flag;
    EXPECT_NE(l.err.find("needs --launcher slurm"), std::string::npos) << l.err;
  }
}

TEST(SbatchArgs, OptionsBecomeLines) {
  EXPECT_EQ(experiment::ParseSbatchArgs(""), std::vector<std::string>{});
  EXPECT_EQ(experiment::ParseSbatchArgs("  --partition=long -A proj  --time 1:00:00 "),
            (std::vector<std::string>{"--partition=long", "-A proj", "--time 1:00:00"}));
  EXPECT_THROW(experiment::ParseSbatchArgs("-o x.out"), InputError);
  EXPECT_THROW(experiment::ParseSbatchArgs("--dependency=afterok:1"), InputError);
  EXPECT_THROW(experiment::ParseSbatchArgs("--x=$HOME"), InputError);
}

TEST(SbatchArgs, TimeLimits) {
  EXPECT_EQ(experiment::SlurmTime(0.2), "0-00:01:00");
  EXPECT_EQ(experiment::SlurmTime(61.5), "0-01:02:00");
  EXPECT_EQ(experiment::SlurmTime(36 * 60), "1-12:00:00");
}

}  // namespace
}  // namespace agrl::testing
