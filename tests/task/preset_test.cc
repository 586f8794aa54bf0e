// The option table and the preset table (assets/presets.yaml): every key
// known, every value printed and read back, bad tables refused in place.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "app/task/internal/yaml.h"
#include "app/task/io.h"
#include "app/task/run_config.h"
#include "tests/support/run.h"

namespace agrl::task {
namespace {

std::vector<PresetCase> Cases() {
  return {{false, true, false}, {false, true, true}, {false, false, false},
          {true, true, false},  {true, true, true},  {true, false, false}};
}

// What config.yaml prints, --config applies: printing a resolved preset and
// reading it into the library defaults gives the same lines.
TEST(Presets, EveryPrintedValueReadsBack) {
  for (const std::string& name : PresetNames())
    for (PresetCase k : Cases()) {
      RunConfig c = ResolvePreset(name, k);
      std::string lines = ConfigLines(c);
      RunConfig back;
      std::set<std::string> set;
      ApplyConfig(YAML::Load(lines), "config.yaml", &back, &set);
      EXPECT_EQ(ConfigLines(back), lines) << name;
      EXPECT_EQ(set.size(), ConfigKeys().size());
    }
}

// The paper preset is the paper's loop on the point world; on the arm with
// demonstrations it keeps the paper's algorithm (one critic, prioritized
// replay, cloning, then a cloning weight that decays from 0.8) with the
// measured deviations. The fast preset's arm values are the ones measured on the arm.
TEST(Presets, ValuesOfTheTable) {
  RunConfig paper = ResolvePreset("paper", {false, true});
  EXPECT_EQ(paper.train.episodes_per_cycle, 5);
  EXPECT_EQ(paper.train.updates_per_cycle, 10);
  EXPECT_EQ(paper.train.total_steps, 1000000);
  EXPECT_TRUE(paper.train.prioritized);
  EXPECT_FALSE(paper.train.agent.twin_critics);
  EXPECT_EQ(paper.train.agent.bc_decay_updates, 30000);
  RunConfig paper_arm = ResolvePreset("paper", {true, true});
  EXPECT_EQ(paper_arm.train.total_steps, 150000);  // within the paper's 1M
  EXPECT_TRUE(paper_arm.train.prioritized);
  EXPECT_FALSE(paper_arm.train.agent.twin_critics);
  EXPECT_EQ(paper_arm.train.agent.policy_delay, 1);
  EXPECT_GT(paper_arm.train.bc_updates, 0);
  EXPECT_EQ(paper_arm.train.agent.bc_lambda_start, 0.8f);
  EXPECT_EQ(paper_arm.train.agent.bc_lambda_end, 0.4f);
  EXPECT_EQ(paper_arm.train.agent.bc_decay_updates, 150000);  // done within the run
  EXPECT_EQ(paper_arm.train.updates_per_step, 1.0);
  EXPECT_LE(paper_arm.train.agent.bc_decay_updates, paper_arm.train.total_steps);
  EXPECT_FALSE(paper_arm.train.crm);
  RunConfig arm = ResolvePreset("fast", {true, true}), point = ResolvePreset("fast", {false, true});
  EXPECT_EQ(arm.train.total_steps, 150000);
  EXPECT_EQ(arm.train.n_step, 3);
  // Past the demonstrator: cloning only where the critic prefers the
  // demonstration's action, at a weight of 0.4, with more exploration.
  EXPECT_TRUE(arm.train.agent.q_filter);
  EXPECT_EQ(arm.train.agent.bc_lambda_start, 0.4f);
  EXPECT_EQ(arm.train.agent.bc_lambda_end, 0.4f);
  EXPECT_EQ(arm.train.exploration_noise, 0.2);
  // A person's few demonstrations keep the values measured for them.
  RunConfig few = ResolvePreset("fast", {true, true, true});
  EXPECT_FALSE(few.train.agent.q_filter);
  EXPECT_EQ(few.train.agent.bc_lambda_start, 0.8f);
  EXPECT_EQ(arm.num_demos, 200);
  EXPECT_EQ(arm.demo.cruise_speed, 0.9);
  EXPECT_EQ(arm.demo.feedback_gain, 11);
  EXPECT_TRUE(arm.train.crm);     // every step replayed in every automaton state
  EXPECT_FALSE(point.train.crm);  // the point world keeps its measured values
  EXPECT_EQ(point.train.total_steps, 30000);
  EXPECT_EQ(point.train.exploration_noise, 0.4);
  EXPECT_EQ(point.train.agent.gamma, 0.99f);
  EXPECT_EQ(point.gamma, 0.99);
}

// Without demonstrations nothing shows the way: in every preset the runs
// without them explore with noise that moves the robot, smooth their
// targets by no more than they explore, start updating the actor at once,
// and (fast) replay every step in every automaton state.
TEST(Presets, NoDemonstrationRunsExplore) {
  for (const std::string& name : PresetNames())
    for (bool arm : {false, true}) {
      SCOPED_TRACE(name + (arm ? " arm" : " point"));
      RunConfig c = ResolvePreset(name, {arm, false});
      if (c.train.agent.twin_critics) {
        EXPECT_LE(c.train.agent.target_noise, c.train.exploration_noise);
      }
      if (name != "fast") continue;
      EXPECT_EQ(c.train.agent.critic_warmup, 0);
      EXPECT_GT(c.train.warmup_steps, 0);
      EXPECT_LT(c.train.noise_theta, 1.0);
      EXPECT_TRUE(c.train.crm);
      EXPECT_TRUE(c.train.normalize_obs);
      EXPECT_LE(c.train.total_steps, 1000000);  // the paper's budget
    }
  // The arm's runs use the whole budget and settle: the learning rates
  // decay to a tenth by its end (policies at constant rates kept moving).
  RunConfig arm = ResolvePreset("fast", {true, false});
  EXPECT_EQ(arm.train.total_steps, 1000000);
  EXPECT_DOUBLE_EQ(arm.train.lr_end, 0.1);
}

// Few demonstrations on the arm (a person's ten) explore as the runs
// without them do and let the cloning weight decay; many (the quick
// experiment's 200) keep the arm's values; the point world has no
// few-demos section.
TEST(Presets, FewDemonstrations) {
  RunConfig many = ResolvePreset("fast", {true, true, false});
  RunConfig few = ResolvePreset("fast", {true, true, true});
  EXPECT_EQ(many.few_demos_below, 50);
  EXPECT_FALSE(many.train.normalize_obs);
  EXPECT_EQ(many.train.total_steps, 150000);
  EXPECT_TRUE(few.train.normalize_obs);
  EXPECT_EQ(few.train.total_steps, 600000);
  EXPECT_EQ(few.train.agent.critic_warmup, 0);
  EXPECT_LE(few.train.agent.target_noise, few.train.exploration_noise);
  EXPECT_FLOAT_EQ(few.train.agent.bc_lambda_end, 0.1f);
  EXPECT_EQ(ConfigLines(ResolvePreset("fast", {false, true, true})),
            ConfigLines(ResolvePreset("fast", {false, true, false})));
  EXPECT_EQ(ResolvePreset("paper", {true, true, false}).few_demos_below, 0);  // the paper's loop

  // A run from a file of 10 demonstrations says so and records the values.
  const std::string dir = testing::TempDir();
  ASSERT_EQ(testing::Agrl({"demos", "generate", "--task", testing::Src("assets/tasks/task1.yaml"),
                           "--n", "10", "--out", dir + "/ten.h5"})
                .exit_code,
            0);
  std::ofstream(dir + "/short.yaml") << "bc_updates: 10\nwarmup_steps: 50\neval_episodes: 1\n";
  testing::RunResult r = testing::Agrl({"train", "--task", testing::Src("assets/tasks/task1.yaml"),
                                        "--demos", dir + "/ten.h5", "--steps", "200", "--config",
                                        dir + "/short.yaml", "--out", dir + "/run"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("10 demonstrations, fewer than few_demos_below (50): the preset's settings "
                       "for few demonstrations"),
            std::string::npos)
      << r.err;
  const std::string cfg = testing::Slurp(dir + "/run/config.yaml");
  EXPECT_NE(cfg.find("\ncrm: true\n"), std::string::npos) << cfg;
  EXPECT_NE(cfg.find("\nfew_demos_below: 50\n"), std::string::npos) << cfg;
}

TEST(Presets, ShowPresetPrintsEveryKeyInEveryCase) {
  testing::RunResult r = testing::Agrl({"train", "--show-preset", "fast"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const ConfigKey& k : ConfigKeys()) {
    std::istringstream in(r.out);
    std::string line;
    bool found = false;
    while (std::getline(in, line)) {
      std::istringstream w(line);
      std::string key, v[6];
      w >> key >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5];
      if (key != k.name) continue;
      found = true;
      for (int i = 0; i < 6; ++i) EXPECT_FALSE(v[i].empty()) << line;
      EXPECT_NE(line.find(k.help), std::string::npos) << line;
    }
    EXPECT_TRUE(found) << k.name;
  }
  r = testing::Agrl({"train", "--show-preset", "nope"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: --preset nope: no such preset in "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(presets: fast, paper)"), std::string::npos) << r.err;
}

TEST(Presets, BadTablesAreRefusedWhereTheyAreWrong) {
  const std::string dir = testing::TempDir();
  struct Case {
    std::string yaml, message;
  };
  const Case cases[] = {
      {"fast:\n  all:\n    total_step: 5\n",
       ":3:5: error: unknown option 'total_step' (expected one of: total_steps,"},
      {"fast:\n  arms:\n    n_step: 5\n",
       ":2:3: error: preset 'fast': unknown section 'arms' (expected one of all,"},
      {"fast:\n  arm:\n    n_step: 0\n",
       ":3:13: error: n_step: expected an integer, at least 1, got '0'"},
      {"fast:\n  arm:\n    prioritized: maybe\n",
       ":3:18: error: prioritized: expected true or false, got 'maybe'"},
      {"fast:\n  arm:\n    demo_order: best\n",
       ":3:17: error: demo_order: expected fixed, shortest or random, got 'best'"},
      {"fast:\n  arm:\n    tau: [1]\n",
       ":3:10: error: tau: expected a number in (0, 1], got a list"},
      {"fast: 3\n", ":1:7: error: preset 'fast': expected a mapping of section: options"},
      {"- fast\n", ":1:1: error: expected a mapping of preset: sections"},
  };
  for (const Case& c : cases) {
    const std::string path = dir + "/presets.yaml";
    std::ofstream(path) << c.yaml;
    try {
      ResolvePreset("fast", {true, true}, path);
      ADD_FAILURE() << c.yaml << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path + c.message, 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace agrl::task
