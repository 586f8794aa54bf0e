// agrl train and agrl eval: the paper's learner on a sim world (the
// composition root wires sim into learn::Env), with progress.csv,
// checkpoints and annotated evaluation videos in the run directory.

#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <yaml-cpp/yaml.h>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "app/task/io.h"
#include "app/media_support.h"
#include "app/runs.h"
#include "app/task/scene_file.h"
#include "app/task/task.h"
#include "app/task/worlds.h"
#include "fsa/export.h"
#include "learn/checkpoint.h"
#include "learn/trainer.h"
#include "media/media.h"

namespace agrl::app {
namespace {

namespace fs = std::filesystem;

// A short fingerprint of the resolved scene for config.yaml (the scene
// itself is scene.yaml beside it).
std::string SceneHash(const std::string& yaml) {
  // The first line names the source file: not part of the world.
  std::string body = yaml.substr(yaml.find('\n') + 1);
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : body) h = (h ^ c) * 1099511628211ULL;
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

struct Setup {
  Task task;
  std::unique_ptr<sim::World> world;
  std::unique_ptr<WorldEnv> env;
  std::unique_ptr<fsa::Automaton> automaton;
  std::unique_ptr<learn::Mdp> mdp;
  learn::ProductOptions product;
  std::string env_name, reward;
};

std::unique_ptr<Setup> MakeSetup(const std::string& task_path, const std::string& env_flag,
                                 const std::string& reward, const sim::SceneSpec* recorded = nullptr) {
  auto s = std::make_unique<Setup>();
  TaskWorld tw = LoadTaskWorld(task_path, env_flag);
  s->task = std::move(tw.task);
  s->world = std::move(tw.world);
  if (recorded != nullptr) {
    // The world the run was trained in, whatever the task file says now.
    s->task.scene = *recorded;
    s->task.scene.horizon = s->task.horizon;
    s->world = WorldOf(s->task.scene);
    CheckTaskFeatures(s->task, s->world->feature_names());
  }
  s->env_name = s->task.env;
  s->env = std::make_unique<WorldEnv>(s->world.get());
  s->automaton = std::make_unique<fsa::Automaton>(fsa::Automaton::Build(s->task.formula()));
  s->reward = reward;
  if (reward == "shaped") {
    s->mdp = learn::MakeShapedMdp(*s->env, *s->automaton, s->task.shaped_regions, s->task.shaped_ordered,
                                  s->task.epsilon);
  } else {
    s->mdp = learn::MakeProductMdp(*s->env, *s->automaton, s->product);
  }
  return s;
}

// Demonstrations as transitions of the MDP. Ours: the Q-appended
// demonstrations (learn). The baseline: (s, a/limit, r_phi, s') with the
// progress bits b tracked along the demonstration.
std::vector<learn::DemoTransition> DemoTransitions(const Setup& s, const sim::DemoFile& f) {
  std::vector<learn::DemoTransition> out;
  const double limit = s.world->action_limit();
  if (s.reward != "shaped") {
    for (const sim::DemoRecord& d : f.demos) {
      std::vector<learn::DemoTransition> one = learn::QAppendedDemo(*s.automaton, s.product, f.feature_names,
                                                                    d.observations, d.actions, d.features, limit);
      out.insert(out.end(), std::make_move_iterator(one.begin()), std::make_move_iterator(one.end()));
    }
    return out;
  }
  std::vector<int> dist_index;
  for (const auto& r : s.task.shaped_regions)
    for (size_t i = 0; i < f.feature_names.size(); ++i)
      if (f.feature_names[i] == "dist_" + r) dist_index.push_back(static_cast<int>(i));
  std::vector<double> dist(dist_index.size());
  for (const sim::DemoRecord& d : f.demos) {
    unsigned b = 0;
    auto bits = [&](int t) {
      for (size_t i = 0; i < dist_index.size(); ++i)
        if (d.features(t, dist_index[i]) < s.task.epsilon && (!s.task.shaped_ordered || b == (1u << i) - 1))
          b |= 1u << i;
    };
    bits(0);
    auto obs = [&](int k) {
      std::vector<float> v(static_cast<size_t>(d.observations.cols()));
      for (size_t j = 0; j < v.size(); ++j) v[j] = static_cast<float>(d.observations(k, static_cast<int>(j)));
      return v;
    };
    for (int t = 0; t < d.length(); ++t) {
      learn::DemoTransition tr;
      tr.obs = obs(t);
      tr.next_obs = obs(t + 1);
      for (int j = 0; j < d.actions.cols(); ++j)
        tr.action.push_back(static_cast<float>(std::clamp(d.actions(t, j) / limit, -1.0, 1.0)));
      for (size_t i = 0; i < dist_index.size(); ++i) dist[i] = d.features(t + 1, dist_index[i]);
      tr.reward = static_cast<float>(learn::ShapedReward(b, dist, s.task.shaped_ordered, s.task.epsilon));
      bits(t + 1);
      tr.terminal = d.q[static_cast<size_t>(t + 1)] == s.automaton->final_state();
      out.push_back(std::move(tr));
      if (out.back().terminal) break;
    }
  }
  return out;
}

struct TrainArgs {
  std::string task, env, preset = "fast", demos, reward = "fsa", out, config;
  bool no_demos = false, resume = false;
  long long steps = -1, video_every = 0, stop_after = 0;
  uint64_t seed = 0;
  int n_demos = 0;  ///< 0: the env's default (50, the paper's; 200 on the arm)
};

std::string Csv(const std::vector<learn::ProgressRow>& rows) {
  std::ostringstream o;
  o << kProgressHeader << "\n";
  for (const auto& r : rows)
    o << r.env_steps << "," << r.updates << "," << r.episodes << "," << r.seconds << ","
      << r.eval.success_rate << "," << r.eval.steps_to_finish_mean << "," << r.eval.robustness_mean
      << "," << r.eval.robustness_std << "," << r.losses.critic << "," << r.losses.actor << ","
      << r.losses.bc << "\n";
  return o.str();
}

// Records one evaluation episode as an annotated video.
// Records one evaluation episode as an annotated video (when `path` is not
// empty) and a filmstrip of its automaton changes (when `filmstrip` is not).
void RecordEpisode(Setup& s, const learn::Agent& agent, uint64_t seed, const std::string& path,
                   const std::string& caption, int hold_q = -1, const std::string& filmstrip = "") {
  media::RecorderOptions o;
  media::Recorder rec(*s.world, *s.automaton, o);
  if (!path.empty()) rec.Begin(path);
  std::vector<double> f(s.world->feature_names().size());
  // Two passes: the features first (for the robustness so far), then frames.
  std::vector<std::vector<double>> rows, states;
  learn::Evaluate(*s.mdp, agent, s.task.formula(), 1, seed, hold_q, [&](int, int, const learn::Mdp&) {
    s.world->Features(f.data());
    rows.push_back(f);
    states.push_back(s.world->SaveState());
  });
  Eigen::MatrixXd m(static_cast<int>(rows.size()), static_cast<int>(f.size()));
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t k = 0; k < f.size(); ++k) m(static_cast<int>(i), static_cast<int>(k)) = rows[i][k];
  std::vector<media::StepInfo> info = AnnotateEpisode(*s.automaton, s.task.formula(), s.world->feature_names(), m);
  for (size_t t = 0; t < states.size(); ++t) {
    s.world->RestoreState(states[t]);
    info[t].caption = caption;
    if (!path.empty()) rec.Frame(*s.world, info[t]);
    if (!filmstrip.empty() && (t == 0 || info[t].q != info[t - 1].q || t + 1 == states.size()))
      rec.AddFilmstripFrame(*s.world, info[t]);
  }
  if (!path.empty()) rec.Finish();
  if (!filmstrip.empty()) rec.WriteFilmstrip(filmstrip);
}

void RunTrain(const TrainArgs& a) {
  fs::path out(a.out);
  std::error_code fec;
  if (fs::exists(out, fec) && !fs::is_directory(out, fec))
    throw InputError("error: --out " + a.out + " is a file, expected a run directory");
  if (!a.resume) {
    std::string held;
    for (const char* f : {"config.yaml", "progress.csv", "demos.h5", "checkpoints/last.h5", "checkpoints/final.h5"})
      if (fs::exists(out / f, fec)) held += (held.empty() ? "" : ", ") + std::string(f);
    if (!held.empty())
      throw InputError("error: --out " + a.out + " already holds a run (" + held +
                       "): pass --resume to continue it, or choose a new --out");
  }
  auto s = MakeSetup(a.task, a.env, a.reward);
  learn::TrainConfig c = learn::Preset(a.preset);
  c.seed = a.seed;
  int n_demos = a.n_demos;
  if (c.preset == "fast" && s->env_name == "point") {
    c.total_steps = 30000;  // half a minute on the point world
    c.eval_every = 5000;
  } else if (c.preset == "fast" && s->env_name == "arm") {
    // Measured on the arm, task 1 (seed 0; success of 10 evaluation
    // episodes): with the point world's settings RL undid behaviour cloning
    // (60 % -> 0-10 % by 40k steps: exploration at 0.4 rad/s per joint hits
    // the table, and the actor followed an untrained critic). A 10k-update
    // critic warm-up, less noise, the cloning weight held at 0.8, 5-step
    // returns and 200 demonstrations (cloning alone: 20 % with 50, 60 %
    // with 200) reach 100 % from 120k steps on.
    c.total_steps = 150000;
    c.exploration_noise = 0.1;
    c.agent.critic_warmup = 10000;
    c.agent.bc_lambda_end = 0.8f;
    c.bc_updates = 10000;
    c.n_step = 5;
    if (n_demos <= 0) n_demos = 200;
  }
  if (c.preset == "fast") {
    // Longer tasks get a longer budget: the fast preset's is for tasks of
    // up to three visits (the paper's). Arm, four disks in order (seed 1,
    // 50 trials): 150k steps 84 %, 200k 80 %, 300k 94 %: each visit beyond
    // two gets the budget once more.
    const int visits = ProgressSteps(*s->automaton);
    if (visits > 3) c.total_steps *= visits - 2;
  }
  if (n_demos <= 0) n_demos = 50;
  // m/s: the generated demonstrations' cruise speed. The policy keeps the
  // pace it clones. Arm, 150k steps, final policies over 50 trials (seed 1):
  // 0.5 m/s: task 1 98 % in 39.0 steps, task 2 96 % in 41.6; 0.8: 98 % in
  // 33.6, 98 % in 35.1; 0.9: 96 % in 32.7, 100 % in 33.4; 1.0: 94 % in 32.9,
  // 100 % in 33.7 (the joints' speed limits, not the demonstrations, then
  // bound the pace).
  // The generated demonstrations: state feedback (see below), overridable
  // by the demo_* keys of --config.
  sim::DemonstratorConfig dc;
  dc.feedback = true;
  dc.cruise_speed = s->env_name == "arm" ? 0.9 : 0.5;
  // m/s: the slowest approach to a disk. Arm, 0.9 m/s, seeds 0 and 1, final
  // policies over 50 trials: 0 (slowing to rest at the aim point): task 1
  // 100 / 96 % in 34.1 / 32.7 steps, task 2 98 / 100 % in 34.0 / 33.4, the
  // failures stalled at a region's boundary; 0.3: 100 / 98 % in 32.5 / 32.4,
  // 100 / 98 % in 33.1 / 33.4; 0.45: task 1 96 / 92 %.
  dc.min_speed = s->env_name == "arm" ? 0.3 : 0.0;
  std::string demo_order = "fixed";
  bool shaped_overrides = false;  // --config sets gamma or failure_penalty  // which allowed disk a generated demonstration visits first
  if (a.steps != -1) {
    if (a.steps < 1) throw InputError("error: --steps " + std::to_string(a.steps) + ": expected at least 1 env step");
    c.total_steps = a.steps;
  }
  if (!a.config.empty()) {
    YAML::Node y;
    try {
      y = YAML::Load(ReadFile(a.config));  // a missing file or a directory: named as such
    } catch (const YAML::Exception& e) {
      throw InputError(a.config + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                       ": error: " + e.msg);
    }
    if (!y.IsMap() && !y.IsNull())
      throw InputError(a.config + ":1:1: error: expected a mapping of option: value");
    // config.yaml's lines that the command line sets, or that report
    // rather than choose: refused by name, never silently ignored.
    const std::map<std::string, std::string> flags = {
        {"task", "the task is --task"},
        {"env", "the world is --env (or the task file's env:)"},
        {"reward", "the reward is --reward"},
        {"preset", "the preset is --preset"},
        {"seed", "the seed is --seed"},
        {"demos", "demonstrations are --demos, --no-demos or --num-demos"},
        {"hidden", "the network sizes are fixed at [100, 100, 100]"},
        {"demo_transitions", "it reports how many demonstration transitions the run had"},
        {"formula", "the formula is the task file's"},
        {"scene", "the scene is the task file's"},
        {"predicates", "the predicates are the task file's"}};
    for (const auto& kv : y) {
      auto it = flags.find(kv.first.as<std::string>());
      if (it != flags.end())
        throw InputError(a.config + ":" + std::to_string(kv.first.Mark().line + 1) + ":" +
                         std::to_string(kv.first.Mark().column + 1) + ": error: '" + it->first +
                         "' cannot be set by --config: " + it->second);
    }
    std::set<std::string> known;
    shaped_overrides = y["gamma"] || y["failure_penalty"];
    auto num = [&](const char* k, auto* v) {
      known.insert(k);
      if (!y[k]) return;
      using T = std::decay_t<decltype(*v)>;
      if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
        // Integers may be written 1e5 or 150000.0, not 1.5.
        const std::string text = y[k].IsScalar() ? y[k].Scalar() : "";
        char* end = nullptr;
        double d = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(d) || d != std::floor(d) || std::fabs(d) > 9e15)
          throw InputError(a.config + ":" + std::to_string(y[k].Mark().line + 1) + ":" +
                           std::to_string(y[k].Mark().column + 1) + ": error: " + k + ": expected an integer, got '" +
                           y[k].as<std::string>("?") + "'");
        *v = static_cast<T>(d);
        return;
      }
      try {
        *v = y[k].as<T>();
      } catch (const YAML::Exception&) {
        throw InputError(a.config + ":" + std::to_string(y[k].Mark().line + 1) + ":" +
                         std::to_string(y[k].Mark().column + 1) + ": error: " + k + ": expected " +
                         (std::is_same_v<std::decay_t<decltype(*v)>, bool> ? "true or false" : "a number") +
                         ", got '" + y[k].as<std::string>("?") + "'");
      }
    };
    num("total_steps", &c.total_steps);
    num("episodes_per_cycle", &c.episodes_per_cycle);
    num("updates_per_cycle", &c.updates_per_cycle);
    num("updates_per_step", &c.updates_per_step);
    num("exploration_noise", &c.exploration_noise);
    num("eval_every", &c.eval_every);
    num("eval_episodes", &c.eval_episodes);
    num("bc_updates", &c.bc_updates);
    num("batch_interaction", &c.batch_interaction);
    num("batch_demo", &c.batch_demo);
    num("actor_lr", &c.agent.actor_lr);
    num("critic_lr", &c.agent.critic_lr);
    num("critic_warmup", &c.agent.critic_warmup);
    num("normalize_q", &c.agent.normalize_q);
    num("action_l2", &c.agent.action_l2);
    num("bc_lambda_start", &c.agent.bc_lambda_start);
    num("bc_lambda_end", &c.agent.bc_lambda_end);
    num("bc_decay_updates", &c.agent.bc_decay_updates);
    num("progress_bonus", &s->product.progress_bonus);
    num("absorbing", &s->product.absorbing);
    num("success_bonus", &s->product.success_bonus);
    num("failure_penalty", &s->product.failure_penalty);
    num("rho_max", &s->product.rho_max);
    num("tau", &c.agent.tau);
    num("twin_critics", &c.agent.twin_critics);
    num("target_noise", &c.agent.target_noise);
    num("target_noise_clip", &c.agent.target_noise_clip);
    num("policy_delay", &c.agent.policy_delay);
    num("gamma", &c.agent.gamma);
    num("curriculum", &c.curriculum);
    num("prioritized", &c.prioritized);
    num("n_step", &c.n_step);
    num("warmup_steps", &c.warmup_steps);
    num("per_alpha", &c.per_alpha);
    num("per_beta_start", &c.per_beta_start);
    num("demo_speed", &dc.cruise_speed);
    num("demo_gain", &dc.feedback_gain);      // 1/s: slowing within demo_speed / demo_gain of a disk
    num("demo_lift", &dc.travel_height);      // m: lift between disks
    num("demo_min_speed", &dc.min_speed);
    known.insert("demo_order");
    if (y["demo_order"]) {
      demo_order = y["demo_order"].as<std::string>("?");
      if (demo_order != "fixed" && demo_order != "shortest" && demo_order != "random")
        throw InputError(a.config + ":" + std::to_string(y["demo_order"].Mark().line + 1) + ":" +
                         std::to_string(y["demo_order"].Mark().column + 1) +
                         ": error: demo_order: expected fixed, shortest or random, got '" + demo_order + "'");
    }
    for (const auto& kv : y) {
      const std::string key = kv.first.as<std::string>();
      if (!known.count(key)) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        throw InputError(a.config + ":" + std::to_string(kv.first.Mark().line + 1) + ":" +
                         std::to_string(kv.first.Mark().column + 1) + ": error: unknown option '" + key +
                         "' (expected one of: " + list + ")");
      }
    }
    // Values in range, each refusal at its line.
    auto range = [&](const char* k, bool ok, const std::string& expected) {
      if (!y[k] || ok) return;
      throw InputError(a.config + ":" + std::to_string(y[k].Mark().line + 1) + ":" +
                       std::to_string(y[k].Mark().column + 1) + ": error: " + k + ": expected " + expected +
                       ", got " + y[k].as<std::string>("?"));
    };
    range("total_steps", c.total_steps >= 1, "at least 1");
    range("n_step", c.n_step >= 1, "at least 1");
    range("episodes_per_cycle", c.episodes_per_cycle >= 1, "at least 1");
    range("updates_per_cycle", c.updates_per_cycle >= 0, "at least 0");
    range("updates_per_step", c.updates_per_step >= 0, "at least 0");
    range("eval_every", c.eval_every >= 1, "at least 1");
    range("eval_episodes", c.eval_episodes >= 1, "at least 1");
    range("batch_interaction", c.batch_interaction >= 1, "at least 1");
    range("batch_demo", c.batch_demo >= 0, "at least 0");
    range("policy_delay", c.agent.policy_delay >= 1, "at least 1");
    range("bc_updates", c.bc_updates >= 0, "at least 0");
    range("critic_warmup", c.agent.critic_warmup >= 0, "at least 0");
    range("warmup_steps", c.warmup_steps >= 0, "at least 0");
    range("gamma", c.agent.gamma > 0 && c.agent.gamma <= 1, "a number in (0, 1]");
    range("tau", c.agent.tau > 0 && c.agent.tau <= 1, "a number in (0, 1]");
    range("actor_lr", c.agent.actor_lr > 0 && std::isfinite(c.agent.actor_lr), "a positive number");
    range("critic_lr", c.agent.critic_lr > 0 && std::isfinite(c.agent.critic_lr), "a positive number");
    range("exploration_noise", c.exploration_noise >= 0 && std::isfinite(c.exploration_noise), "a number >= 0");
    range("target_noise", c.agent.target_noise >= 0 && std::isfinite(c.agent.target_noise), "a number >= 0");
    range("target_noise_clip", c.agent.target_noise_clip >= 0 && std::isfinite(c.agent.target_noise_clip), "a number >= 0");
    range("bc_lambda_start", c.agent.bc_lambda_start >= 0 && c.agent.bc_lambda_start <= 1, "a number in [0, 1]");
    range("bc_lambda_end", c.agent.bc_lambda_end >= 0 && c.agent.bc_lambda_end <= 1, "a number in [0, 1]");
    range("bc_decay_updates", c.agent.bc_decay_updates >= 0, "at least 0");
    range("action_l2", c.agent.action_l2 >= 0 && std::isfinite(c.agent.action_l2), "a number >= 0");
    range("per_alpha", c.per_alpha >= 0 && c.per_alpha <= 1, "a number in [0, 1]");
    range("per_beta_start", c.per_beta_start >= 0 && c.per_beta_start <= 1, "a number in [0, 1]");
    range("rho_max", s->product.rho_max > 0, "a positive number");
    range("success_bonus", std::isfinite(s->product.success_bonus), "a finite number");
    range("failure_penalty", std::isfinite(s->product.failure_penalty), "a finite number");
    range("progress_bonus", std::isfinite(s->product.progress_bonus), "a finite number");
    range("demo_speed", dc.cruise_speed > 0 && std::isfinite(dc.cruise_speed), "a positive number (m/s)");
    range("demo_gain", dc.feedback_gain > 0 && std::isfinite(dc.feedback_gain), "a positive number (1/s)");
    range("demo_lift", dc.travel_height >= 0 && std::isfinite(dc.travel_height), "a number >= 0 (m)");
    range("demo_min_speed", dc.min_speed >= 0 && std::isfinite(dc.min_speed), "a number >= 0 (m/s)");
  }
  s->product.gamma = c.agent.gamma;
  if (a.reward != "shaped") {
    s->mdp = learn::MakeProductMdp(*s->env, *s->automaton, s->product);
  } else if (shaped_overrides) {
    // The baseline with the run's gamma and failure penalty (made with the
    // defaults otherwise: the paper's runs, bit for bit).
    s->mdp = learn::MakeShapedMdp(*s->env, *s->automaton, s->task.shaped_regions, s->task.shaped_ordered,
                                  s->task.epsilon, s->product.gamma, s->product.failure_penalty);
  }
  std::error_code ec;
  fs::create_directories(out / "checkpoints", ec);
  fs::create_directories(out / "videos", ec);
  if (ec || access(out.c_str(), W_OK) != 0)
    throw InputError("error: cannot create the run directory " + a.out + ": " + ec.message());
  // One writer per run directory: an advisory lock held until exit.
  {
    const std::string lock = (out / ".lock").string();
    int fd = open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw InputError("error: cannot create " + lock + ": " + std::strerror(errno));
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      char pid[32] = "";
      ssize_t n = pread(fd, pid, sizeof pid - 1, 0);
      pid[n > 0 ? n : 0] = '\0';
      close(fd);
      throw InputError("error: another agrl process" + std::string(pid[0] ? " (pid " + std::string(pid) + ")" : "") +
                       " is writing the run in " + a.out + "; wait for it or stop it first");
    }
    std::string me = std::to_string(getpid());
    if (ftruncate(fd, 0) != 0 || pwrite(fd, me.data(), me.size(), 0) < 0) {
      // The pid is for the message only; the lock is what matters.
    }
    // fd stays open (and locked) for the life of the process.
  }
  // Demonstrations: the given file, or generated by the scripted demonstrator.
  std::vector<learn::DemoTransition> demos;
  if (!a.no_demos) {
    std::string path = a.demos;
    if (path.empty()) {
      path = (out / "demos.h5").string();
      if (!fs::exists(path)) {
        sim::SceneSpec demo_scene = s->task.scene;
        demo_scene.horizon = 100000;
        std::unique_ptr<sim::World> dw = WorldOf(demo_scene);
        // The paper's demonstrations last about 12 s, but an episode is
        // horizon / 20 Hz = 5 s, and a timed demonstration is not a function
        // of the state (it starts every leg at rest): demonstrations for
        // training use the state-feedback style, at a speed that finishes
        // well inside the horizon.
        DemoGeneration g;
        g.n = n_demos;
        g.seed_base = 500000 + a.seed * 1000;
        g.max_attempts = 3 * n_demos;
        g.require_all = false;
        g.config = dc;
        g.order = demo_order == "shortest" ? DiskOrder::kShortest
                  : demo_order == "random" ? DiskOrder::kRandom
                                           : DiskOrder::kFixed;
        sim::DemoFile f = GenerateDemos(s->task, *dw, *s->automaton, g);
        sim::WriteDemoFile(path, f);
      }
    }
    sim::DemoFile f;
    try {
      f = sim::ReadDemoFile(path);
    } catch (const sim::DemoFileError& e) {
      throw InputError(e.what());
    }
    if (f.env != s->env_name)
      throw InputError(path + ": error: demonstrations of the " + f.env + " world, training on " + s->env_name);
    if (f.feature_names != s->world->feature_names() || f.demos.empty() ||
        f.demos[0].observations.cols() != s->world->observation_size())
      throw InputError(path + ": error: the demonstrations were recorded in another scene (their features or "
                       "observations are not this world's): generate them for this task");
    demos = DemoTransitions(*s, f);
  }
  // The resolved configuration and the automaton, beside the results.
  const std::string scene_yaml = SceneYaml(s->task.scene);
  std::ostringstream cfg;
  const learn::AgentConfig& ag = c.agent;
  auto flag = [](bool b) { return b ? "true" : "false"; };
  cfg << "task: " << fs::absolute(a.task).lexically_normal().string() << "\nenv: " << s->env_name << "\nreward: " << a.reward << "\npreset: " << c.preset
      << "\nseed: " << c.seed << "\ntotal_steps: " << c.total_steps << "\nepisodes_per_cycle: " << c.episodes_per_cycle
      << "\nupdates_per_cycle: " << c.updates_per_cycle << "\nupdates_per_step: " << c.updates_per_step
      << "\nbatch_interaction: " << c.batch_interaction << "\nbatch_demo: " << (demos.empty() ? 0 : c.batch_demo)
      << "\nexploration_noise: " << c.exploration_noise << "\ncurriculum: " << flag(c.curriculum)
      << "\neval_every: " << c.eval_every << "\neval_episodes: " << c.eval_episodes << "\nbc_updates: " << c.bc_updates
      << "\nprioritized: " << flag(c.prioritized) << "\nper_alpha: " << c.per_alpha
      << "\nper_beta_start: " << c.per_beta_start << "\nn_step: " << c.n_step << "\nwarmup_steps: " << c.warmup_steps
      << "\nactor_lr: " << ag.actor_lr << "\ncritic_lr: " << ag.critic_lr << "\ngamma: " << ag.gamma
      << "\ntau: " << ag.tau << "\nbc_lambda_start: " << ag.bc_lambda_start << "\nbc_lambda_end: " << ag.bc_lambda_end
      << "\nbc_decay_updates: " << ag.bc_decay_updates << "\ncritic_warmup: " << ag.critic_warmup
      << "\nnormalize_q: " << flag(ag.normalize_q) << "\naction_l2: " << ag.action_l2
      << "\ntwin_critics: " << flag(ag.twin_critics) << "\ntarget_noise: " << ag.target_noise
      << "\ntarget_noise_clip: " << ag.target_noise_clip << "\npolicy_delay: " << ag.policy_delay
      << "\nrho_max: " << s->product.rho_max << "\nsuccess_bonus: " << s->product.success_bonus
      << "\nfailure_penalty: " << s->product.failure_penalty << "\nabsorbing: " << flag(s->product.absorbing)
      << "\nprogress_bonus: " << s->product.progress_bonus << "\nhidden: [100, 100, 100]"
      << "\ndemos: " << (a.no_demos ? "none" : a.demos.empty() ? "generated " + std::to_string(n_demos) : a.demos)
      << "\ndemo_speed: " << dc.cruise_speed << "\ndemo_gain: " << dc.feedback_gain
      << "\ndemo_lift: " << dc.travel_height << "\ndemo_min_speed: " << dc.min_speed << "\ndemo_order: " << demo_order << "\ndemo_transitions: " << demos.size() << "\nformula: \"" << s->task.formula().ToString() << "\"\n"
      << "predicates: " << PredicatesJson(*s->task.predicates) << "\nscene: " << SceneHash(scene_yaml) << "\n";
  if (a.resume) {
    std::string saved;
    try {
      saved = ReadFile((out / "config.yaml").string());
    } catch (const InputError&) {
      throw InputError("error: --resume: " + a.out + " has no config.yaml (nothing to resume)");
    }
    if (saved != cfg.str()) {
      std::istringstream x(saved), y(cfg.str());
      std::string lx, ly;
      while (std::getline(x, lx) && std::getline(y, ly) && lx == ly) {
      }
      throw InputError("error: --resume: the run in " + a.out + " was started with '" + lx + "', now '" + ly +
                       "': pass the same options (or start a new --out)");
    }
  }
  WriteFileAtomic((out / "config.yaml").string(), cfg.str());
  WriteFileAtomic((out / "scene.yaml").string(), scene_yaml);
  WriteFileAtomic((out / "automaton.dot").string(), fsa::ToDot(*s->automaton));
  WriteFileAtomic((out / "automaton.json").string(), fsa::ToJson(*s->automaton));
  WriteAutomatonPng(*s->automaton, (out / "automaton.png").string());

  learn::Trainer trainer(*s->mdp, s->task.formula(), c, std::move(demos));
  std::vector<learn::ProgressRow> rows;
  const std::string last_path = (out / "checkpoints" / "last.h5").string();
  if (a.resume) {
    learn::CheckpointMeta m;
    learn::TrainerSnapshot snap;
    snap.obs.resize(s->mdp->observation_size(), 0);
    snap.next_obs.resize(s->mdp->observation_size(), 0);
    snap.actions.resize(s->mdp->action_size(), 0);
    try {
      learn::LoadCheckpoint(last_path, &trainer.agent(), &m);
      learn::LoadTrainerSnapshot(last_path, &snap);
    } catch (const learn::CheckpointError& e) {
      throw InputError(std::string(e.what()) + " (--resume needs the run's checkpoints/last.h5)");
    }
    if (m.formula != s->task.formula().ToString() || m.obs_size != s->mdp->observation_size())
      throw InputError(last_path + ": error: the checkpoint is of another task (" + m.formula + ")");
    trainer.Restore(snap);
    rows = ReadProgressCsv((out / "progress.csv").string(), snap.env_steps);
    std::fprintf(stderr, "resuming %s at %lld env steps\n", a.out.c_str(), snap.env_steps);
  }
  bool tty = isatty(2);
  auto t0 = std::chrono::steady_clock::now();
  media::InstallInterruptHandler();
  learn::CheckpointMeta meta;
  meta.formula = s->task.formula().ToString();
  meta.env = s->env_name;
  meta.reward = a.reward;
  meta.obs_size = s->mdp->observation_size();
  meta.action_size = s->mdp->action_size();
  meta.action_limit = s->mdp->action_limit();
  meta.config = cfg.str();
  meta.scene = scene_yaml;
  long long next_video = a.video_every > 0 ? (trainer.env_steps() / a.video_every + 1) * a.video_every : 0;
  if (a.video_every > 0 && !a.resume) next_video = a.video_every;
  auto save = [&](const std::string& name, bool with_trainer) {
    meta.env_steps = trainer.env_steps();
    meta.episodes = trainer.episodes();
    learn::TrainerSnapshot snap;
    if (with_trainer) snap = trainer.Snapshot();
    learn::SaveCheckpoint((out / "checkpoints" / name).string(), trainer.agent(), meta,
                          with_trainer ? &snap : nullptr);
  };
  const long long start_steps = trainer.env_steps();
  auto stop = [&] { return media::Interrupted() || (a.stop_after > 0 && trainer.env_steps() >= a.stop_after); };
  learn::EvalResult last = trainer.Run(
      [&](const learn::ProgressRow& r) {
        rows.push_back(r);
        WriteFileAtomic((out / "progress.csv").string(), Csv(rows));
        save("last.h5", true);
        double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        double rate = static_cast<double>(r.env_steps - start_steps) / std::max(secs, 1e-9);
        char eta[32] = "--:--";
        if (rate > 0) {
          long long left = static_cast<long long>(std::max<double>(0, static_cast<double>(c.total_steps - r.env_steps) / rate));
          std::snprintf(eta, sizeof eta, "%lld:%02lld", left / 60, left % 60);
        }
        char line[256];
        int filled = static_cast<int>(30.0 * static_cast<double>(r.env_steps) / static_cast<double>(std::max<long long>(1, c.total_steps)));
        std::snprintf(line, sizeof line, "[%-30s] %lld/%lld steps  %.0f steps/s  ETA %s  success %.2f  rho %.3f",
                      std::string(static_cast<size_t>(std::clamp(filled, 0, 30)), '#').c_str(), r.env_steps,
                      c.total_steps, rate, eta, r.eval.success_rate, r.eval.robustness_mean);
        if (tty) {
          std::fprintf(stderr, "\r%s", line);
        } else {
          std::fprintf(stderr, "%s\n", line);
        }
        if (a.video_every > 0 && r.env_steps >= next_video) {
          char name[64];
          std::snprintf(name, sizeof name, "eval_%08lld.mp4", r.env_steps);
          RecordEpisode(*s, trainer.agent(), 900000, (out / "videos" / name).string(),
                        "evaluation at " + std::to_string(r.env_steps) + " env steps");
          next_video += a.video_every;
        }
      },
      stop);
  if (tty) std::fprintf(stderr, "\n");
  save("last.h5", true);
  if (trainer.env_steps() < c.total_steps) {
    throw InputError(std::string(media::Interrupted() ? "interrupted" : "stopped") + " at " +
                     std::to_string(trainer.env_steps()) + " env steps: checkpoints/last.h5 holds the run; continue it "
                     "with the same command and --resume");
  }
  save("final.h5", false);
  RecordEpisode(*s, trainer.agent(), 900000, (out / "videos" / "final.mp4").string(),
                "final policy, " + std::to_string(trainer.env_steps()) + " env steps");
  // Resumed at its end, the run evaluated nothing new: report its last evaluation.
  if (trainer.env_steps() == start_steps && !rows.empty()) last = rows.back().eval;
  std::cout << "run " << a.out << ": " << trainer.env_steps() << " env steps, success "
            << last.success_rate << ", steps to finish " << last.steps_to_finish_mean << ", robustness "
            << last.robustness_mean << " +- " << last.robustness_std << "\n";
}

struct EvalArgs {
  std::string run, hold_q, video;
  int episodes = 10, video_episode = 0;
  uint64_t seed = 0;
  bool json = false;
};

void RunEval(const EvalArgs& a) {
  if (a.video_episode >= a.episodes)
    throw InputError("error: --video-episode " + std::to_string(a.video_episode) + ": expected less than --episodes (" +
                     std::to_string(a.episodes) + ")");
  std::vector<std::string> names;
  learn::EvalResult r = EvaluateRunDir(a.run, a.episodes, a.seed, a.hold_q, a.video, "", a.video_episode, &names);
  // The failed episodes: where the automaton stopped and why.
  struct Failure {
    int episode, steps;
    std::string q, reason;
  };
  std::vector<Failure> failures;
  for (size_t e = 0; e < r.outcomes.size(); ++e) {
    const learn::EpisodeOutcome& o = r.outcomes[e];
    if (o.success) continue;
    std::string q = o.q >= 0 && o.q < static_cast<int>(names.size()) ? names[static_cast<size_t>(o.q)] : "?";
    failures.push_back({static_cast<int>(e), o.steps, q, q == "trap" ? "trap" : o.terminated ? "terminated" : "timeout"});
  }
  if (a.json) {
    std::cout << "{\"episodes\": " << r.episodes << ", \"success_rate\": " << fsa::JsonNumber(r.success_rate)
              << ", \"steps_to_finish_mean\": " << fsa::JsonNumber(r.steps_to_finish_mean)
              << ", \"robustness_mean\": " << fsa::JsonNumber(r.robustness_mean)
              << ", \"robustness_std\": " << fsa::JsonNumber(r.robustness_std) << ", \"failures\": [";
    for (size_t i = 0; i < failures.size(); ++i)
      std::cout << (i ? ", " : "") << "{\"episode\": " << failures[i].episode << ", \"steps\": " << failures[i].steps
                << ", \"q\": \"" << failures[i].q << "\", \"reason\": \"" << failures[i].reason << "\"}";
    std::cout << "]}\n";
  } else {
    std::cout << "episodes " << r.episodes << "\nsuccess rate " << r.success_rate << "\nsteps to finish "
              << r.steps_to_finish_mean << "\nrobustness " << r.robustness_mean << " +- " << r.robustness_std << "\n";
    for (const Failure& f : failures)
      std::cout << "failed: episode " << f.episode << ", " << f.reason << " after " << f.steps << " steps in "
                << f.q << " (--video-episode " << f.episode << " records it)\n";
  }
}

}  // namespace

std::vector<learn::ProgressRow> ReadProgressCsv(const std::string& path, long long env_steps) {
  std::ifstream in(path);
  if (!in) throw InputError("error: cannot read " + path);
  std::vector<learn::ProgressRow> rows;
  std::string line;
  std::getline(in, line);
  if (line != kProgressHeader)
    throw InputError(path + ":1: error: expected the header " + std::string(kProgressHeader));
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string f;
    try {
      while (std::getline(ss, f, ',')) v.push_back(std::stod(f));
    } catch (const std::exception&) {
      throw InputError(path + ":" + std::to_string(n) + ": error: expected numbers");
    }
    if (v.size() != 11) throw InputError(path + ":" + std::to_string(n) + ": error: expected 11 fields");
    learn::ProgressRow r;
    r.env_steps = static_cast<long long>(v[0]);
    if (r.env_steps > env_steps) break;
    r.updates = static_cast<long long>(v[1]);
    r.episodes = static_cast<long long>(v[2]);
    r.seconds = v[3];
    r.eval.success_rate = v[4];
    r.eval.steps_to_finish_mean = v[5];
    r.eval.robustness_mean = v[6];
    r.eval.robustness_std = v[7];
    r.losses = {static_cast<float>(v[8]), static_cast<float>(v[9]), static_cast<float>(v[10])};
    rows.push_back(r);
  }
  return rows;
}

learn::EvalResult EvaluateRunDir(const std::string& run_dir, int episodes, uint64_t seed, const std::string& hold_q,
                                 const std::string& video, const std::string& filmstrip, int video_episode,
                                 std::vector<std::string>* state_names) {
  fs::path run(run_dir);
  std::string cfg_path = (run / "config.yaml").string();
  YAML::Node cfg;
  try {
    cfg = YAML::LoadFile(cfg_path);
  } catch (const YAML::Exception&) {
    throw InputError("error: " + run_dir + " is not a run directory (no readable config.yaml)");
  }
  std::unique_ptr<sim::SceneSpec> recorded;
  if (fs::exists(run / "scene.yaml")) {
    std::string text = ReadFile((run / "scene.yaml").string());
    YAML::Node node;
    try {
      node = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw InputError((run / "scene.yaml").string() + ": error: " + e.msg);
    }
    recorded = std::make_unique<sim::SceneSpec>(ParseScene(node, (run / "scene.yaml").string(), "/"));
  }
  auto s = MakeSetup(cfg["task"].as<std::string>(), cfg["env"].as<std::string>(), cfg["reward"].as<std::string>(),
                     recorded.get());
  learn::AgentConfig ac;
  learn::Agent agent(s->mdp->observation_size(), s->mdp->action_size(), ac, 0);
  learn::CheckpointMeta meta;
  try {
    learn::LoadCheckpoint((run / "checkpoints" / "final.h5").string(), &agent, &meta, true);
  } catch (const learn::CheckpointError& e) {
    throw InputError(e.what());
  }
  if (meta.formula != s->task.formula().ToString() || meta.obs_size != s->mdp->observation_size())
    throw InputError("error: the checkpoint was trained on " + meta.formula + ", not this task");
  int hold = -1;
  if (!hold_q.empty()) {
    for (const auto& st : s->automaton->states())
      if (st.name == hold_q) hold = st.id;
    if (hold < 0) throw InputError("error: --hold-q " + hold_q + ": no such automaton state");
  }
  learn::EvalResult r = learn::Evaluate(*s->mdp, agent, s->task.formula(), episodes, 700000 + seed, hold);
  if (!video.empty() || !filmstrip.empty()) {
    if (!video.empty()) CheckWritable(video);
    if (!filmstrip.empty()) CheckWritable(filmstrip);
    // The same seed as Evaluate()'s episode `video_episode`: the same episode.
    RecordEpisode(*s, agent, 700000 + seed + static_cast<uint64_t>(video_episode), video,
                  "evaluation of " + fs::path(run_dir).filename().string(), hold, filmstrip);
  }
  if (state_names != nullptr) {
    state_names->clear();
    for (const auto& st : s->automaton->states()) state_names->push_back(st.name);
  }
  return r;
}

void RegisterLearnCommands(CLI::App* app) {
  auto t = std::make_shared<TrainArgs>();
  CLI::App* train = app->add_subcommand("train", "Train a policy: behaviour cloning, then DDPG (paper) or TD3 (fast) with a demonstration buffer");
  train->add_option("--task", t->task, "task file")->required();
  train->add_option("--env", t->env, "arm or point (default: the task's)")->check(CLI::IsMember({"arm", "point"}));
  train->add_option("--preset", t->preset, "paper or fast")->check(CLI::IsMember({"paper", "fast"}));
  train->add_option("--config", t->config, "YAML overrides of the preset (total_steps, updates_per_cycle, ...)");
  auto* demos = train->add_option("--demos", t->demos, "demonstrations (.h5); default: generate them (see --num-demos)");
  train->add_flag("--no-demos", t->no_demos, "train without demonstrations")->excludes(demos);
  train->add_option("--reward", t->reward, "fsa (ours) or shaped (the baseline)")->check(CLI::IsMember({"fsa", "shaped"}));
  train->add_option("--num-demos", t->n_demos, "demonstrations to generate when --demos is not given (default 50, the paper's; 200 on the arm)")
      ->check(Count(1));
  train->add_option("--steps", t->steps, "env steps (default: paper 1,000,000; fast: 30,000 on the point world, 150,000 on the arm, more for tasks of more than three visits)")->check(Count(1));
  train->add_option("--seed", t->seed, "seed")->check(Seed());
  train->add_option("--video-every", t->video_every, "an evaluation video every N env steps (0: the final one only)");
  train->add_option("--out", t->out, "run directory")->required();
  train->add_flag("--resume", t->resume, "continue the run in --out from checkpoints/last.h5, bit for bit");
  train->add_option("--stop-after", t->stop_after, "stop as if interrupted after N env steps (then --resume)")
      ->check(Count(1));
  train->callback([t] { RunTrain(*t); });

  auto e = std::make_shared<EvalArgs>();
  CLI::App* ev = app->add_subcommand("eval", "Evaluate a trained policy from q0 (or with q held)");
  ev->add_option("run", e->run, "run directory")->required();
  ev->add_option("--episodes", e->episodes, "episodes")->check(Count(1));
  ev->add_option("--seed", e->seed, "seed")->check(Seed());
  ev->add_option("--hold-q", e->hold_q, "hold the automaton in this state (e.g. q1)");
  ev->add_option("--video", e->video, "also record an episode (--video-episode, default 0) as a video");
  ev->add_option("--video-episode", e->video_episode, "the episode --video records")->check(Count(0));
  ev->add_flag("--json", e->json, "print JSON");
  ev->callback([e] { RunEval(*e); });
}

}  // namespace agrl::app
