// agrl train and agrl eval: the paper's learner on a sim world (the
// composition root wires sim into learn::Env), with progress.csv,
// checkpoints and annotated evaluation videos in the run directory.

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <yaml-cpp/yaml.h>

#include "app/commands.h"
#include "app/io.h"
#include "app/media_support.h"
#include "app/task.h"
#include "app/worlds.h"
#include "fsa/export.h"
#include "learn/checkpoint.h"
#include "learn/trainer.h"
#include "media/media.h"

namespace agrl::app {
namespace {

namespace fs = std::filesystem;

// learn::Env over a sim world.
class WorldEnv final : public learn::Env {
 public:
  explicit WorldEnv(sim::World* w) : w_(w) {}
  int observation_size() const override { return w_->observation_size(); }
  int action_size() const override { return w_->action_size(); }
  double action_limit() const override { return w_->action_limit(); }
  const std::vector<std::string>& feature_names() const override { return w_->feature_names(); }
  int horizon() const override { return w_->horizon(); }
  void Reset(uint64_t seed) override { w_->Reset(seed); }
  learn::EnvStep Step(const double* a) override {
    sim::StepResult r = w_->Step(a);
    return {r.terminated, r.truncated};
  }
  void Observe(double* o) const override { w_->Observe(o); }
  void Features(double* f) const override { w_->Features(f); }

 private:
  sim::World* w_;
};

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
                                 const std::string& reward) {
  auto s = std::make_unique<Setup>();
  Task probe = LoadTask(task_path, sim::MakePointWorld()->feature_names());
  s->env_name = env_flag.empty() ? probe.env : env_flag;
  s->world = MakeWorld(s->env_name, probe.horizon);
  s->task = LoadTask(task_path, s->world->feature_names());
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

// Demonstrations as transitions of the MDP: (s ++ onehot(q), a/limit, r, s' ++ onehot(q')).
std::vector<learn::DemoTransition> DemoTransitions(const Setup& s, const sim::DemoFile& f) {
  std::vector<learn::DemoTransition> out;
  const int no = s.world->observation_size(), nq = s.automaton->num_states();
  const bool product = s.reward != "shaped";
  const double limit = s.world->action_limit();
  std::vector<int> dist_index;
  for (const auto& r : s.task.shaped_regions)
    for (size_t i = 0; i < f.feature_names.size(); ++i)
      if (f.feature_names[i] == "dist_" + r) dist_index.push_back(static_cast<int>(i));
  for (const sim::DemoRecord& d : f.demos) {
    unsigned b = 0;
    auto bits = [&](int t) {
      for (size_t i = 0; i < dist_index.size(); ++i)
        if (d.features(t, dist_index[i]) < s.task.epsilon && (!s.task.shaped_ordered || b == (1u << i) - 1))
          b |= 1u << i;
    };
    bits(0);
    for (int t = 0; t < d.length(); ++t) {
      learn::DemoTransition tr;
      auto obs = [&](int k, std::vector<float>* v) {
        v->assign(static_cast<size_t>(no + (product ? nq : 0)), 0.0f);
        for (int j = 0; j < no; ++j) (*v)[j] = static_cast<float>(d.observations(k, j));
        if (product) (*v)[no + d.q[k]] = 1.0f;
      };
      obs(t, &tr.obs);
      obs(t + 1, &tr.next_obs);
      for (int j = 0; j < d.actions.cols(); ++j)
        tr.action.push_back(static_cast<float>(std::clamp(d.actions(t, j) / limit, -1.0, 1.0)));
      if (product) {
        tr.reward = static_cast<float>(d.rewards[t]);
        tr.terminal = d.q[t + 1] == s.automaton->final_state();
      } else {
        std::vector<double> dist;
        for (int i : dist_index) dist.push_back(d.features(t + 1, i));
        tr.reward = static_cast<float>(learn::ShapedReward(b, dist, s.task.shaped_ordered, s.task.epsilon));
        bits(t + 1);
        tr.terminal = d.q[t + 1] == s.automaton->final_state();
      }
      out.push_back(std::move(tr));
      if (tr.terminal) break;
    }
  }
  return out;
}

struct TrainArgs {
  std::string task, env, preset = "fast", demos, reward = "fsa", out, config;
  bool no_demos = false;
  long long steps = -1, video_every = 0;
  uint64_t seed = 0;
  int n_demos = 50;
};

std::string Csv(const std::vector<learn::ProgressRow>& rows) {
  std::ostringstream o;
  o << "env_steps,updates,episodes,seconds,success_rate,steps_to_finish,robustness_mean,"
       "robustness_std,critic_loss,actor_loss,bc_loss\n";
  for (const auto& r : rows)
    o << r.env_steps << "," << r.updates << "," << r.episodes << "," << r.seconds << ","
      << r.eval.success_rate << "," << r.eval.steps_to_finish_mean << "," << r.eval.robustness_mean
      << "," << r.eval.robustness_std << "," << r.losses.critic << "," << r.losses.actor << ","
      << r.losses.bc << "\n";
  return o.str();
}

// Records one evaluation episode as an annotated video.
void RecordEpisode(Setup& s, const learn::Agent& agent, uint64_t seed, const std::string& path,
                   const std::string& caption, int hold_q = -1) {
  media::RecorderOptions o;
  media::Recorder rec(*s.world, *s.automaton, o);
  rec.Begin(path);
  std::vector<std::vector<double>> rows;
  std::vector<double> f(s.world->feature_names().size());
  // Two passes: the features first (for the robustness so far), then frames.
  std::vector<std::vector<double>> states;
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
    rec.Frame(*s.world, info[t]);
  }
  rec.Finish();
}

void RunTrain(const TrainArgs& a) {
  fs::path out(a.out);
  std::error_code ec;
  fs::create_directories(out / "checkpoints", ec);
  fs::create_directories(out / "videos", ec);
  if (ec || access(out.c_str(), W_OK) != 0)
    throw InputError("error: cannot create the run directory " + a.out + ": " + ec.message());
  auto s = MakeSetup(a.task, a.env, a.reward);
  learn::TrainConfig c = learn::Preset(a.preset);
  c.seed = a.seed;
  if (a.steps > 0) {
    c.total_steps = a.steps;
  } else if (s->env_name == "point") {
    c.total_steps = 30000;  // seconds on the point world
    c.eval_every = 5000;
  }
  if (!a.config.empty()) {
    YAML::Node y;
    try {
      y = YAML::LoadFile(a.config);
    } catch (const YAML::Exception& e) {
      throw InputError(a.config + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                       ": error: " + e.msg);
    }
    auto num = [&](const char* k, auto* v) {
      if (y[k]) *v = y[k].as<std::decay_t<decltype(*v)>>();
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
    num("tau", &c.agent.tau);
    num("gamma", &c.agent.gamma);
    num("exploration_noise", &c.exploration_noise);
    num("curriculum", &c.curriculum);
    num("prioritized", &c.prioritized);
  }
  if (a.reward != "shaped") s->mdp = learn::MakeProductMdp(*s->env, *s->automaton, s->product);
  // Demonstrations: the given file, or generated by the scripted demonstrator.
  std::vector<learn::DemoTransition> demos;
  if (!a.no_demos) {
    std::string path = a.demos;
    if (path.empty()) {
      path = (out / "demos.h5").string();
      if (!fs::exists(path)) {
        std::unique_ptr<sim::World> dw = MakeWorld(s->env_name, 100000);
        AutomatonChooser chooser(*s->automaton, dw->feature_names());
        // The paper's demonstrations last about 12 s, but an episode is
        // horizon / 20 Hz = 5 s: demonstrations for training are paced to
        // finish within 70 % of the horizon, or cloning them cannot succeed.
        sim::DemonstratorConfig dc;
        dc.mean_duration = 0.7 * s->task.horizon * s->world->control_period();
        dc.dwell = 0.15;
        sim::DemoFile f;
        f.env = s->env_name;
        f.formula = s->task.formula().ToString();
        f.predicates = PredicatesJson(*s->task.predicates);
        f.obs_keys = ObsKeys(*dw);
        f.feature_names = dw->feature_names();
        for (int i = 0; static_cast<int>(f.demos.size()) < a.n_demos && i < 3 * a.n_demos; ++i) {
          sim::Trajectory tr = sim::Demonstrate(*dw, 500000 + a.seed * 1000 + i, chooser, dc);
          if (!tr.finished || !Satisfies(s->task.formula(), dw->feature_names(), tr.features)) continue;
          sim::DemoRecord d{tr.observations, tr.actions, tr.states, tr.features, {}, {}};
          AnnotateDemo(*s->automaton, dw->feature_names(), &d);
          f.demos.push_back(std::move(d));
        }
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
    demos = DemoTransitions(*s, f);
  }
  // The resolved configuration and the automaton, beside the results.
  std::ostringstream cfg;
  cfg << "task: " << a.task << "\nenv: " << s->env_name << "\nreward: " << a.reward << "\npreset: " << c.preset
      << "\nseed: " << c.seed << "\ntotal_steps: " << c.total_steps << "\nepisodes_per_cycle: "
      << c.episodes_per_cycle << "\nupdates_per_cycle: " << c.updates_per_cycle << "\nupdates_per_step: " << c.updates_per_step << "\nbatch_interaction: "
      << c.batch_interaction << "\nbatch_demo: " << (demos.empty() ? 0 : c.batch_demo)
      << "\nexploration_noise: " << c.exploration_noise << "\ncurriculum: " << (c.curriculum ? "true" : "false")
      << "\neval_every: " << c.eval_every << "\neval_episodes: " << c.eval_episodes << "\nbc_updates: "
      << c.bc_updates << "\nprioritized_replay: " << (c.prioritized ? "true" : "false") << "\nper_alpha: "
      << c.per_alpha << "\nper_beta_start: " << c.per_beta_start << "\nactor_lr: " << c.agent.actor_lr
      << "\ncritic_lr: " << c.agent.critic_lr << "\ngamma: " << c.agent.gamma << "\ntau: " << c.agent.tau
      << "\nbc_lambda: [" << c.agent.bc_lambda_start << ", " << c.agent.bc_lambda_end << ", "
      << c.agent.bc_decay_updates << "]\nhidden: [100, 100, 100]\ndemo_transitions: " << demos.size()
      << "\nformula: \"" << s->task.formula().ToString() << "\"\n";
  WriteFileAtomic((out / "config.yaml").string(), cfg.str());
  WriteFileAtomic((out / "automaton.dot").string(), fsa::ToDot(*s->automaton));
  WriteFileAtomic((out / "automaton.json").string(), fsa::ToJson(*s->automaton));
  WriteAutomatonPng(*s->automaton, (out / "automaton.png").string());

  learn::Trainer trainer(*s->mdp, s->task.formula(), c, std::move(demos));
  std::vector<learn::ProgressRow> rows;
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
  long long next_video = a.video_every;
  auto save = [&](const std::string& name) {
    meta.env_steps = trainer.env_steps();
    learn::SaveCheckpoint((out / "checkpoints" / name).string(), trainer.agent(), meta);
  };
  learn::EvalResult last = trainer.Run(
      [&](const learn::ProgressRow& r) {
        rows.push_back(r);
        WriteFileAtomic((out / "progress.csv").string(), Csv(rows));
        save("last.h5");
        double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        double rate = r.env_steps / std::max(secs, 1e-9);
        double eta = (c.total_steps - r.env_steps) / std::max(rate, 1e-9);
        char line[256];
        int filled = static_cast<int>(30.0 * r.env_steps / std::max<long long>(1, c.total_steps));
        std::snprintf(line, sizeof line, "[%-30s] %lld/%lld steps  %.0f steps/s  ETA %d:%02d  success %.2f  rho %.3f",
                      std::string(static_cast<size_t>(std::clamp(filled, 0, 30)), '#').c_str(), r.env_steps,
                      c.total_steps, rate, static_cast<int>(eta) / 60, static_cast<int>(eta) % 60,
                      r.eval.success_rate, r.eval.robustness_mean);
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
      [] { return media::Interrupted(); });
  if (tty) std::fprintf(stderr, "\n");
  save("final.h5");
  RecordEpisode(*s, trainer.agent(), 900000, (out / "videos" / "final.mp4").string(),
                "final policy, " + std::to_string(trainer.env_steps()) + " env steps");
  std::cout << "run " << a.out << ": " << trainer.env_steps() << " env steps, success "
            << last.success_rate << ", steps to finish " << last.steps_to_finish_mean << ", robustness "
            << last.robustness_mean << " +- " << last.robustness_std << "\n";
  if (media::Interrupted()) throw InputError("interrupted: checkpoints/final.h5 holds the policy so far");
}

struct EvalArgs {
  std::string run, hold_q, video;
  int episodes = 10;
  uint64_t seed = 0;
  bool json = false;
};

void RunEval(const EvalArgs& a) {
  fs::path run(a.run);
  std::string cfg_path = (run / "config.yaml").string();
  YAML::Node cfg;
  try {
    cfg = YAML::LoadFile(cfg_path);
  } catch (const YAML::Exception&) {
    throw InputError("error: " + a.run + " is not a run directory (no readable config.yaml)");
  }
  auto s = MakeSetup(cfg["task"].as<std::string>(), cfg["env"].as<std::string>(), cfg["reward"].as<std::string>());
  learn::AgentConfig ac;
  learn::Agent agent(s->mdp->observation_size(), s->mdp->action_size(), ac, 0);
  learn::CheckpointMeta meta;
  try {
    learn::LoadCheckpoint((run / "checkpoints" / "final.h5").string(), &agent, &meta);
  } catch (const learn::CheckpointError& e) {
    throw InputError(e.what());
  }
  if (meta.formula != s->task.formula().ToString() || meta.obs_size != s->mdp->observation_size())
    throw InputError("error: the checkpoint was trained on " + meta.formula + ", not this task");
  int hold = -1;
  if (!a.hold_q.empty()) {
    for (const auto& st : s->automaton->states())
      if (st.name == a.hold_q) hold = st.id;
    if (hold < 0) throw InputError("error: --hold-q " + a.hold_q + ": no such automaton state");
  }
  learn::EvalResult r = learn::Evaluate(*s->mdp, agent, s->task.formula(), a.episodes, 700000 + a.seed, hold);
  if (!a.video.empty()) {
    CheckWritable(a.video);
    RecordEpisode(*s, agent, 700000 + a.seed, a.video, "evaluation of " + a.run, hold);
  }
  if (a.json) {
    std::cout << "{\"episodes\": " << r.episodes << ", \"success_rate\": " << fsa::JsonNumber(r.success_rate)
              << ", \"steps_to_finish_mean\": " << fsa::JsonNumber(r.steps_to_finish_mean)
              << ", \"robustness_mean\": " << fsa::JsonNumber(r.robustness_mean)
              << ", \"robustness_std\": " << fsa::JsonNumber(r.robustness_std) << "}\n";
  } else {
    std::cout << "episodes " << r.episodes << "\nsuccess rate " << r.success_rate << "\nsteps to finish "
              << r.steps_to_finish_mean << "\nrobustness " << r.robustness_mean << " +- " << r.robustness_std << "\n";
  }
}

}  // namespace

void RegisterLearnCommands(CLI::App* app) {
  auto t = std::make_shared<TrainArgs>();
  CLI::App* train = app->add_subcommand("train", "Train a policy: BC, then DDPG with PER and demonstrations");
  train->add_option("--task", t->task, "task file")->required();
  train->add_option("--env", t->env, "arm or point (default: the task's)")->check(CLI::IsMember({"arm", "point"}));
  train->add_option("--preset", t->preset, "paper or fast")->check(CLI::IsMember({"paper", "fast"}));
  train->add_option("--config", t->config, "YAML overrides of the preset (total_steps, updates_per_cycle, ...)");
  auto* demos = train->add_option("--demos", t->demos, "demonstrations (.h5); default: generate 50");
  train->add_flag("--no-demos", t->no_demos, "train without demonstrations")->excludes(demos);
  train->add_option("--reward", t->reward, "fsa (ours) or shaped (the baseline)")->check(CLI::IsMember({"fsa", "shaped"}));
  train->add_option("--steps", t->steps, "env steps (default: the preset's; point world: 30,000)");
  train->add_option("--seed", t->seed, "seed");
  train->add_option("--video-every", t->video_every, "an evaluation video every N env steps (0: the final one only)");
  train->add_option("--out", t->out, "run directory")->required();
  train->callback([t] { RunTrain(*t); });

  auto e = std::make_shared<EvalArgs>();
  CLI::App* ev = app->add_subcommand("eval", "Evaluate a trained policy from q0 (or with q held)");
  ev->add_option("run", e->run, "run directory")->required();
  ev->add_option("--episodes", e->episodes, "episodes")->check(CLI::PositiveNumber);
  ev->add_option("--seed", e->seed, "seed");
  ev->add_option("--hold-q", e->hold_q, "hold the automaton in this state (e.g. q1)");
  ev->add_option("--video", e->video, "also record episode 0 as a video");
  ev->add_flag("--json", e->json, "print JSON");
  ev->callback([e] { RunEval(*e); });
}

}  // namespace agrl::app
