// agrl train / eval / experiment / plot end to end on the point world: the
// learning claim of the learn issue, bit-exact --resume through the CLI,
// and every output of an experiment (and that --resume redoes nothing).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/seeds.h"
#include "learn/checkpoint.h"
#include "media/media.h"
#include "tests/support/run.h"

namespace agrl::experiment {
namespace {

namespace fs = std::filesystem;
using testing::RunResult;

std::string Src(const std::string& p) { return testing::SourceDir() + "/" + p; }

RunResult Agrl(std::vector<std::string> args) {
  args.insert(args.begin(), testing::AgrlBinary());
  return testing::Run(args);
}

double JsonField(const std::string& json, const std::string& key) {
  size_t at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return -1e9;
  return std::stod(json.substr(at + key.size() + 4));
}

// A number of a YAML mapping agrl wrote ("key: value" on a line of its own).
double YamlNumber(const std::string& yaml, const std::string& key) {
  size_t at = yaml.find("\n" + key + ": ");
  if (at == std::string::npos && yaml.rfind(key + ": ", 0) == 0)
    return std::stod(yaml.substr(key.size() + 2));
  if (at == std::string::npos) return -1e9;
  return std::stod(yaml.substr(at + key.size() + 3));
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string FirstLine(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  return line;
}

// The claim: on the point world, task 1 with (generated)
// demonstrations reaches >= 90 % success from q0 with the default budget
// (30,000 env steps, about half a minute). Seeded: the same every run.
// Without demonstrations the fast preset's no-demo settings (counterfactual
// experience, OU exploration, warm-up, normalisation) learn task 1 on the
// point world: seeded, 100k env steps, about 25 s. Seeds 0, 1, 2 measured
// 100 %, 94 % and 98 % over 50 trials.
TEST(Train, PointWorldTask1WithoutDemonstrations) {
  std::string dir = testing::TempDir() + "/nodemo";
  fs::remove_all(dir);
  RunResult r = Agrl({"train", "--task", Src("assets/tasks/task1.yaml"), "--env", "point",
                      "--no-demos", "--seed", "0", "--video-every", "0", "--out", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string cfg = Slurp((fs::path(dir) / "config.yaml").string());
  for (const char* line : {"crm: true", "normalize_obs: true", "noise_theta: 0.15",
                           "critic_warmup: 0", "total_steps: 100000"})
    EXPECT_NE(cfg.find(std::string("\n") + line + "\n"), std::string::npos) << line;
  EXPECT_FALSE(fs::exists(fs::path(dir) / "demos.h5"));
  RunResult e = Agrl({"eval", dir, "--episodes", "50", "--json"});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_GE(JsonField(e.out, "success_rate"), 0.9) << e.out;
  EXPECT_LT(JsonField(e.out, "steps_to_finish_mean"), 40) << e.out;
  fs::remove_all(dir);
}

TEST(Train, PointWorldTask1WithDemonstrations) {
  std::string dir = testing::TempDir() + "/run";
  RunResult r = Agrl({"train", "--task", Src("assets/tasks/task1.yaml"), "--env", "point", "--seed",
                      "1", "--out", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f :
       {"config.yaml", "automaton.dot", "automaton.json", "automaton.png", "progress.csv",
        "demos.h5", "checkpoints/final.h5", "checkpoints/last.h5", "videos/final.mp4"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / f)) << f;
  EXPECT_EQ(FirstLine(fs::path(dir) / "progress.csv"),
            "env_steps,updates,episodes,seconds,success_rate,steps_to_finish,robustness_mean,"
            "robustness_std,"
            "critic_loss,actor_loss,bc_loss");
  RunResult e = Agrl({"eval", dir, "--episodes", "50", "--json"});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_EQ(JsonField(e.out, "episodes"), 50);
  EXPECT_GE(JsonField(e.out, "success_rate"), 0.9) << e.out;
  EXPECT_LT(JsonField(e.out, "steps_to_finish_mean"), 50) << e.out;
  EXPECT_GT(JsonField(e.out, "robustness_mean"), -0.05) << e.out;
  // Holding q fixed runs a per-state skill (it never reaches qf).
  RunResult held = Agrl({"eval", dir, "--episodes", "3", "--hold-q", "q1", "--json"});
  ASSERT_EQ(held.exit_code, 0) << held.err;
  EXPECT_EQ(JsonField(held.out, "success_rate"), 0);
  // Every failed episode is listed with where the automaton stopped and why.
  const std::string entry = "\"q\": \"q1\", \"reason\": \"timeout\"}";
  size_t listed = 0;
  for (size_t at = held.out.find(entry); at != std::string::npos; at = held.out.find(entry, at + 1))
    ++listed;
  EXPECT_EQ(listed, 3u) << held.out;
  EXPECT_NE(held.out.find("{\"episode\": 2, \"steps\": 100,"), std::string::npos) << held.out;
  // --video-episode records a chosen episode, here a failed one.
  RunResult text = Agrl({"eval", dir, "--episodes", "3", "--hold-q", "q1", "--video",
                         (fs::path(dir) / "fail.mp4").string(), "--video-episode", "2"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("failed: episode 2, timeout after 100 steps in q1"), std::string::npos)
      << text.out;
  EXPECT_EQ(testing::VideoFrames(fs::path(dir) / "fail.mp4"), 101);
  RunResult past = Agrl({"eval", dir, "--episodes", "3", "--video",
                         (fs::path(dir) / "x.mp4").string(), "--video-episode", "3"});
  EXPECT_EQ(past.exit_code, 2);
  EXPECT_NE(past.err.find("--video-episode 3"), std::string::npos) << past.err;
  RunResult bad = Agrl({"eval", dir, "--hold-q", "q9"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("q9"), std::string::npos) << bad.err;
}

// Stopping a run (as SIGINT does) and continuing it with --resume gives the
// uninterrupted run's final checkpoint, byte for byte.
// Training's videos show a success and a failure when the evaluation has
// both (four disks on the point world just after behaviour cloning: 7 of
// 10), the failure's last second saying why; final.mp4 records episodes of
// its own. agrl eval --episodes-to-record picks what --video holds.
TEST(Train, VideosHoldASuccessAndAFailure) {
  std::string dir = testing::TempDir() + "/videos";
  fs::remove_all(dir);
  RunResult r = Agrl({"train", "--task", Src("assets/tasks/four_disks.yaml"), "--env", "point",
                      "--seed", "0", "--end-after", "500", "--video-every", "500", "--out", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string progress = Slurp((fs::path(dir) / "progress.csv").string());
  ASSERT_NE(progress.find("\n670,"), std::string::npos) << progress;
  ASSERT_NE(progress.find(",0.7,"), std::string::npos) << progress;  // both kinds at 670 steps
  // One episode is at most horizon + 1 = 101 frames: more is two episodes.
  const int periodic = testing::VideoFrames(fs::path(dir) / "videos/eval_00000670.mp4");
  EXPECT_GT(periodic, 101);
  EXPECT_LE(periodic, 202);
  const int final_frames = testing::VideoFrames(fs::path(dir) / "videos/final.mp4");
  EXPECT_GT(final_frames, 101);
  EXPECT_NE(final_frames, periodic);  // other episodes than the last evaluation's

  const std::string v = dir + "/v.mp4";
  RunResult failure = Agrl({"eval", dir, "--video", v, "--episodes-to-record", "failure"});
  ASSERT_EQ(failure.exit_code, 0) << failure.err;
  const int failure_frames = testing::VideoFrames(v);
  EXPECT_EQ(failure_frames, 101);  // a timeout: the whole horizon
  RunResult success = Agrl({"eval", dir, "--video", v, "--episodes-to-record", "success"});
  ASSERT_EQ(success.exit_code, 0) << success.err;
  const int success_frames = testing::VideoFrames(v);
  EXPECT_LT(success_frames, 101);  // it ends in qf
  RunResult all = Agrl({"eval", dir, "--video", v, "--episodes-to-record", "all"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_GT(testing::VideoFrames(v), success_frames + failure_frames);
  RunResult two = Agrl({"eval", dir, "--video", v, "--episodes-to-record", "2"});
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_GE(testing::VideoFrames(v), 4);
  EXPECT_LE(testing::VideoFrames(v), 202);
  RunResult none = Agrl({"eval", dir, "--hold-q", "q1", "--episodes", "2", "--video",
                         dir + "/none.mp4", "--episodes-to-record", "success"});
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_NE(none.err.find("no episode of the 2 was a success"), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(dir + "/none.mp4"));
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--video", v, "--episodes-to-record", "11"},
        {"--video", v, "--episodes-to-record", "some"},
        {"--episodes-to-record", "all"},
        {"--video", v, "--episodes-to-record", "all", "--video-episode", "1"}}) {
    std::vector<std::string> args = {"eval", dir};
    args.insert(args.end(), bad.begin(), bad.end());
    RunResult b = Agrl(args);
    EXPECT_EQ(b.exit_code, 2) << bad.back() << ": " << b.err;
  }
  fs::remove_all(dir);
}

TEST(Train, ResumeContinuesBitForBit) {
  std::string tmp = testing::TempDir();
  std::vector<std::string> common = {"train", "--task",  Src("assets/tasks/task2.yaml"),
                                     "--env", "point",   "--seed",
                                     "3",     "--steps", "3000"};
  auto with = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> a = common;
    a.insert(a.end(), extra.begin(), extra.end());
    a.push_back("--out");
    a.push_back(out);
    return Agrl(a);
  };
  ASSERT_EQ(with({}, tmp + "/straight").exit_code, 0);
  RunResult stopped = with({"--stop-after", "1200"}, tmp + "/resumed");
  EXPECT_EQ(stopped.exit_code, 2);
  EXPECT_NE(stopped.err.find("--resume"), std::string::npos) << stopped.err;
  EXPECT_FALSE(fs::exists(tmp + "/resumed/checkpoints/final.h5"));
  RunResult resumed = with({"--resume"}, tmp + "/resumed");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(Slurp(tmp + "/straight/checkpoints/final.h5"),
            Slurp(tmp + "/resumed/checkpoints/final.h5"));
  // Other options than the run's: a clear error, nothing overwritten.
  std::vector<std::string> other = {"train", "--task",         Src("assets/tasks/task2.yaml"),
                                    "--env", "point",          "--seed",
                                    "4",     "--steps",        "3000",
                                    "--out", tmp + "/resumed", "--resume"};
  RunResult mismatch = Agrl(other);
  EXPECT_EQ(mismatch.exit_code, 2);
  EXPECT_NE(mismatch.err.find("seed: 3"), std::string::npos) << mismatch.err;
  RunResult nothing = with({"--resume"}, tmp + "/empty");
  EXPECT_EQ(nothing.exit_code, 2);
  EXPECT_NE(nothing.err.find("nothing to resume"), std::string::npos) << nothing.err;
  // A bad --config names the file, line and column.
  std::ofstream(tmp + "/bad.yaml") << "n_step: 3\nexploration_nosie: 0.1\n";
  RunResult bad = with({"--config", tmp + "/bad.yaml"}, tmp + "/bad");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.yaml:2:1: error: unknown option 'exploration_nosie'"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(tmp + "/bad"));
}

std::vector<float> Policy(const fs::path& checkpoint) {
  learn::CheckpointMeta m = learn::ReadCheckpointMeta(checkpoint.string());
  learn::Agent agent(m.obs_size, m.action_size, learn::AgentConfig{}, 0);
  learn::LoadCheckpoint(checkpoint.string(), &agent, &m, /*policy_only=*/true);
  const Eigen::VectorXf& p = agent.actor.params();
  return {p.data(), p.data() + p.size()};
}

// --end-after N ends a run, evaluated, after N steps with its whole
// budget's schedules: its policy is the full run's at N (stopped there with
// --stop-after), not that of a run whose budget is N, whose learning rates
// and replay beta decay over the N steps.
TEST(Train, EndAfterIsTheFirstPartOfTheFullRun) {
  std::string tmp = testing::TempDir();
  std::ofstream(tmp + "/decay.yaml") << "lr_end: 0.1\nprioritized: true\n";
  auto run = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> a = {"train", "--task",      Src("assets/tasks/task1.yaml"),
                                  "--env", "point",       "--seed",
                                  "5",     "--num-demos", "10"};
    a.insert(a.end(), {"--config", tmp + "/decay.yaml", "--out", tmp + "/" + out});
    a.insert(a.end(), extra.begin(), extra.end());
    return Agrl(a);
  };
  RunResult ended = run({"--steps", "4000", "--end-after", "2000"}, "ended");
  ASSERT_EQ(ended.exit_code, 0) << ended.err;
  EXPECT_EQ(run({"--steps", "4000", "--stop-after", "2000"}, "stopped").exit_code, 2);
  ASSERT_EQ(run({"--steps", "2000"}, "short").exit_code, 0);
  const std::string config = Slurp(tmp + "/ended/config.yaml");
  EXPECT_NE(config.find("\ntotal_steps: 2000\n"), std::string::npos) << config;
  EXPECT_NE(config.find("\nschedule_steps: 4000\n"), std::string::npos) << config;
  EXPECT_TRUE(fs::exists(tmp + "/ended/videos/final.mp4"));
  const std::vector<float> full = Policy(tmp + "/stopped/checkpoints/last.h5");
  EXPECT_EQ(Policy(tmp + "/ended/checkpoints/final.h5"), full);
  EXPECT_NE(Policy(tmp + "/short/checkpoints/final.h5"), full);
  // Resumed, the ended run is done; a bad value is named.
  RunResult again = run({"--steps", "4000", "--end-after", "2000", "--resume"}, "ended");
  EXPECT_EQ(again.exit_code, 0) << again.err;
  RunResult bad = run({"--end-after", "0"}, "bad");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--end-after"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(tmp + "/bad"));
}

// agrl experiment with a tiny budget: every output exists and is well
// formed, and --resume trains, evaluates and records nothing again.
TEST(Experiment, EndToEndOnThePointWorld) {
  fs::path out = testing::TempDir() + "/exp";
  std::vector<std::string> args = {
      "experiment", "--env", "point",     "--steps",          "1500",   "--seeds", "1",
      "--tasks",    "1,2",   "--methods", "ours,shaped-demo", "--jobs", "2",       "--episodes",
      "4",          "--out", out.string()};
  RunResult r = Agrl(args);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  // Training seeds from 3: the presets were chosen on 0-2.
  const std::vector<std::string> runs = {"task1-ours-seed3", "task1-shaped-demo-seed3",
                                         "task2-ours-seed3", "task2-shaped-demo-seed3"};
  // Each run that ends says how far the experiment is.
  for (int k = 1; k <= 4; ++k)
    EXPECT_NE(r.out.find(" s (" + std::to_string(k) + " of 4, "), std::string::npos) << k << r.out;
  for (const auto& run : runs) {
    EXPECT_TRUE(fs::exists(out / "runs" / run / "checkpoints/final.h5")) << run;
    EXPECT_TRUE(fs::exists(out / "runs" / run / "final_eval.yaml")) << run;
    EXPECT_TRUE(fs::exists(out / "runs" / run / "final_eval_tuning.yaml")) << run;
  }
  for (const char* f : {"learning_curves", "success_rate"}) {
    for (const char* ext : {".png", ".svg", ".csv", ".gp"})
      EXPECT_TRUE(fs::exists(out / "figures" / (std::string(f) + ext))) << f << ext;
    render::Image png = media::ReadPng((out / "figures" / (std::string(f) + ".png")).string());
    EXPECT_GT(png.width, 300);
    EXPECT_GT(png.height, 200);
  }
  EXPECT_EQ(FirstLine(out / "figures/learning_curves.csv"),
            "panel,method,env_steps,robustness_mean,robustness_std,success_rate");
  // The env-steps axis ends at the last evaluation (about 1.6k steps), its
  // ticks round and labelled exactly.
  const std::string gp = Slurp(out / "figures/learning_curves.gp");
  EXPECT_NE(gp.find("set autoscale xfix\nset xtics ('0' 0, '500' 500, '1k' 1000, '1.5k' 1500)\n"),
            std::string::npos)
      << gp;
  EXPECT_EQ(FirstLine(out / "figures/success_rate.csv"),
            "method,task1_success_rate,task1_success_low,task1_success_high,task2_success_rate,"
            "task2_success_low,task2_success_high");
  // The columns of earlier versions first, in their order; the intervals after them.
  EXPECT_EQ(FirstLine(out / "table_steps.csv"),
            "method,task1_steps,task1_steps_paper,task1_success_rate,task2_steps,task2_steps_paper,"
            "task2_success_rate,task1_steps_low,task1_steps_high,task1_success_low,"
            "task1_success_high,task2_steps_low,task2_steps_high,task2_success_low,"
            "task2_success_high");
  std::string table = Slurp(out / "table_steps.md");
  EXPECT_NE(table.find("| Ours | "), std::string::npos) << table;
  EXPECT_NE(table.find("36.5"), std::string::npos) << table;  // the paper's column
  EXPECT_NE(table.find("Held out: 4 held-out scenes per run (stream 0"), std::string::npos)
      << table;
  std::string report = Slurp(out / "report.md");
  for (const char* s :
       {"figures/learning_curves.png", "figures/success_rate.png", "videos/task1-ours.mp4",
        "task1_filmstrip.png", "```yaml", "**Held out.**", "## In-sample and held out",
        "## Differences: what the intervals say", "training seed 3", "not the seeds 0-2"})
    EXPECT_NE(report.find(s), std::string::npos) << s;
  // The experiment's held-out evaluation is agrl eval --eval-seed 0's, and
  // its tuning-scene one agrl eval --seed 0's, trial for trial.
  {
    const std::string run = (out / "runs" / runs[0]).string();
    RunResult held = Agrl({"eval", run, "--eval-seed", "0", "--episodes", "4", "--json"});
    ASSERT_EQ(held.exit_code, 0) << held.err;
    EXPECT_NE(held.out.find("\"scenes\": \"held-out\""), std::string::npos) << held.out;
    const std::string cached = Slurp(out / "runs" / runs[0] / "final_eval.yaml");
    EXPECT_NE(
        cached.find("first_scene: " + std::to_string(base::SeedFor(base::Stream::kHeldOut, 0))),
        std::string::npos)
        << cached;
    EXPECT_NEAR(YamlNumber(cached, "success_rate"), JsonField(held.out, "success_rate"), 1e-12)
        << cached;
    EXPECT_NEAR(YamlNumber(cached, "robustness_mean"), JsonField(held.out, "robustness_mean"), 1e-9)
        << cached;
    RunResult tuning = Agrl({"eval", run, "--seed", "0", "--episodes", "50", "--json"});
    ASSERT_EQ(tuning.exit_code, 0) << tuning.err;
    const std::string cached_tuning = Slurp(out / "runs" / runs[0] / "final_eval_tuning.yaml");
    EXPECT_NE(cached_tuning.find("first_scene: 700000"), std::string::npos) << cached_tuning;
    EXPECT_NEAR(YamlNumber(cached_tuning, "robustness_mean"),
                JsonField(tuning.out, "robustness_mean"), 1e-9)
        << cached_tuning;
    RunResult both = Agrl({"eval", run, "--seed", "1", "--eval-seed", "0"});
    EXPECT_EQ(both.exit_code, 2);
  }
  for (const char* v : {"task1-ours", "task1-shaped-demo", "task2-ours", "task2-shaped-demo"}) {
    int frames = testing::VideoFrames(out / "videos" / (std::string(v) + ".mp4"));
    EXPECT_GE(frames, 2) << v;
    EXPECT_LE(frames, 101) << v;  // at most the horizon + 1 states
  }
  EXPECT_GT(media::ReadPng((out / "videos/task1_filmstrip.png").string()).width, 0);

  // --resume: nothing is trained, evaluated or recorded again.
  auto stamp = [&](const fs::path& p) { return fs::last_write_time(p); };
  auto before_ckpt = stamp(out / "runs" / runs[0] / "checkpoints/final.h5");
  auto before_eval = stamp(out / "runs" / runs[0] / "final_eval.yaml");
  auto before_video = stamp(out / "videos/task1-ours.mp4");
  args.push_back("--resume");
  RunResult again = Agrl(args);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  size_t skipped = 0;
  for (size_t at = again.out.find("skipped"); at != std::string::npos;
       at = again.out.find("skipped", at + 1))
    ++skipped;
  EXPECT_EQ(skipped, runs.size()) << again.out;
  EXPECT_EQ(again.out.find("training ("), std::string::npos) << again.out;
  EXPECT_EQ(stamp(out / "runs" / runs[0] / "checkpoints/final.h5"), before_ckpt);
  EXPECT_EQ(stamp(out / "runs" / runs[0] / "final_eval.yaml"), before_eval);
  EXPECT_EQ(stamp(out / "videos/task1-ours.mp4"), before_video);
  // A run stopped after its last checkpoint (no `done`) is resumed, not
  // trained again from scratch.
  fs::remove(out / "runs" / runs[1] / "done");
  RunResult resumed = Agrl(args);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find(runs[1] + ": resuming"), std::string::npos) << resumed.out;
  std::string log = Slurp(out / "runs" / runs[1] / "train.log");
  EXPECT_NE(log.find("resuming"), std::string::npos);
  EXPECT_EQ(log.find("steps to finish 0,"), std::string::npos)
      << log;  // the last evaluation, not an empty one
  EXPECT_TRUE(fs::exists(out / "runs" / runs[1] / "done"));
  // --resume with other options than the runs were made with: refused before
  // anything runs, naming each run's file and the keys that differ.
  {
    std::vector<std::string> other = args;
    auto steps = std::find(other.begin(), other.end(), "--steps");
    ASSERT_NE(steps, other.end());
    *(steps + 1) = "1600";
    auto before = stamp(out / "runs" / runs[0] / "checkpoints/final.h5");
    RunResult changed = Agrl(other);
    EXPECT_EQ(changed.exit_code, 2) << changed.out;
    EXPECT_NE(changed.err.find(
                  "error: --resume: 4 of the experiment's runs were made with other options"),
              std::string::npos)
        << changed.err;
    EXPECT_NE(changed.err.find((out / "runs" / runs[0] / "config.yaml").string() +
                               ":\n    total_steps: 1500, now 1600"),
              std::string::npos)
        << changed.err;
    EXPECT_NE(changed.err.find("(and 1 more)"), std::string::npos) << changed.err;
    EXPECT_EQ(stamp(out / "runs" / runs[0] / "checkpoints/final.h5"), before);
  }
  // Without --resume an existing experiment is not overwritten.
  args.pop_back();
  RunResult refused = Agrl(args);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--resume"), std::string::npos) << refused.err;

  // agrl plot: the learning-curve figure of any runs.
  RunResult plot = Agrl({"plot", (out / "runs" / runs[0]).string(),
                         (out / "runs" / runs[1]).string(), "--out", (out / "mine.png").string()});
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  EXPECT_GT(media::ReadPng((out / "mine.png").string()).width, 300);
  EXPECT_TRUE(fs::exists(out / "mine.csv"));
  EXPECT_TRUE(fs::exists(out / "mine.gp"));
  RunResult not_a_run = Agrl({"plot", out.string(), "--out", (out / "x.png").string()});
  EXPECT_EQ(not_a_run.exit_code, 2);
  EXPECT_NE(not_a_run.err.find("not a run directory"), std::string::npos) << not_a_run.err;
}

}  // namespace
}  // namespace agrl::experiment

namespace agrl::experiment {
namespace {

// --tasks takes task files: a scene of the user's, with no paper column.
TEST(Experiment, TaskFilesAsTasks) {
  fs::path out = testing::TempDir() + "/exp";
  RunResult r = testing::Run({testing::AgrlBinary(), "experiment", "--env", "point", "--steps",
                              "1500", "--seeds", "1", "--tasks",
                              testing::SourceDir() + "/assets/tasks/avoid_hazard.yaml", "--methods",
                              "ours", "--episodes", "2", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(out / "runs" / "avoid_hazard-ours-seed3" / "checkpoints" / "final.h5"));
  EXPECT_TRUE(fs::exists(out / "runs" / "avoid_hazard-ours-seed3" / "scene.yaml"));
  std::ifstream in(out / "table_steps.md");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("| Method | avoid_hazard: steps (ours) | avoid_hazard: steps (paper) | "
                          "avoid_hazard: success |"),
            std::string::npos)
      << ss.str();
  EXPECT_NE(ss.str().find(" | — | "), std::string::npos) << ss.str();
  fs::remove_all(out.parent_path());
}

// The fair baseline and the clean ablation: shaped-plus observes the
// regions it has reached and gets ours' bonuses, ours-no-bonus has none;
// the report says what each buys.
TEST(Experiment, TheRewardAblation) {
  fs::path out = testing::TempDir() + "/ablation";
  RunResult r = testing::Run({testing::AgrlBinary(), "experiment", "--env", "point", "--steps",
                              "1500", "--seeds", "1", "--first-seed", "5", "--tasks", "1",
                              "--methods", "ours,ours-no-bonus,shaped-demo,shaped-plus",
                              "--episodes", "3", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const fs::path runs = out / "runs";
  EXPECT_EQ(Slurp(runs / "task1-ours-no-bonus-seed5" / "method.yaml"),
            "success_bonus: 0\nprogress_bonus: 0\n");
  const std::string no_bonus = Slurp(runs / "task1-ours-no-bonus-seed5" / "config.yaml");
  EXPECT_NE(no_bonus.find("\nsuccess_bonus: 0"), std::string::npos) << no_bonus;
  const std::string plus = Slurp(runs / "task1-shaped-plus-seed5" / "config.yaml");
  EXPECT_NE(plus.find("reward: shaped-plus"), std::string::npos) << plus;
  EXPECT_NE(plus.find("\nsuccess_bonus: 20"), std::string::npos) << plus;
  // Its policy sees the point world's observation and one bit per region.
  const learn::CheckpointMeta plus_meta = learn::ReadCheckpointMeta(
      (runs / "task1-shaped-plus-seed5" / "checkpoints/final.h5").string());
  const learn::CheckpointMeta ours_meta = learn::ReadCheckpointMeta(
      (runs / "task1-shaped-demo-seed5" / "checkpoints/final.h5").string());
  EXPECT_EQ(plus_meta.obs_size, ours_meta.obs_size + 3);
  const std::string report = Slurp(out / "report.md");
  for (const char* s : {"## What the automaton reward buys, and what the bonuses buy",
                        "| Task 1 | automaton (q observed) | ",
                        "| Task 1 | shaped (plus: the sub-goals met observed) | ",
                        "ours against the shaped reward plus", "`shaped-plus`", "training seed 5"})
    EXPECT_NE(report.find(s), std::string::npos) << s << "\n" << report;
  fs::remove_all(out);
}

}  // namespace
}  // namespace agrl::experiment

#include <chrono>
#include <csignal>
#include <thread>

namespace agrl::experiment {
namespace {

// A run directory has one writer: a second `agrl train` into it (even with
// --resume) is refused while the first runs; without --resume a directory
// that holds a run is refused.
TEST(Train, OneWriterPerRunDirectory) {
  std::string dir = testing::TempDir() + "/run";
  std::string cmd = testing::AgrlBinary() + " train --task " + testing::SourceDir() +
                    "/assets/tasks/task1.yaml --env point --steps 400000 --seed 1 --out " + dir +
                    " > /dev/null 2>&1 & echo $! > " + dir + ".pid";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (int i = 0; i < 600 && !fs::exists(fs::path(dir) / "config.yaml"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(fs::path(dir) / "config.yaml"));
  std::ifstream pf(dir + ".pid");
  int pid = 0;
  pf >> pid;
  RunResult again = testing::Run(
      {testing::AgrlBinary(), "train", "--task", testing::SourceDir() + "/assets/tasks/task1.yaml",
       "--env", "point", "--steps", "400000", "--seed", "1", "--resume", "--out", dir});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_EQ(again.err, "error: another agrl process (pid " + std::to_string(pid) +
                           ") is writing the run in " + dir + "; wait for it or stop it first\n");
  RunResult fresh = testing::Run({testing::AgrlBinary(), "train", "--task",
                                  testing::SourceDir() + "/assets/tasks/task1.yaml", "--env",
                                  "point", "--out", dir});
  EXPECT_EQ(fresh.exit_code, 2);
  EXPECT_NE(fresh.err.find("error: --out " + dir + " already holds a run (config.yaml"),
            std::string::npos)
      << fresh.err;
  kill(pid, SIGKILL);
  for (int i = 0; i < 100 && kill(pid, 0) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  fs::remove_all(fs::path(dir).parent_path());
}

}  // namespace
}  // namespace agrl::experiment
