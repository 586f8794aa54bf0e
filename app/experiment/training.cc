// Training runs and their evaluation: the paper's learner on a sim world
// (sim wired into learn::Env), with progress.csv, checkpoints and annotated
// evaluation videos in the run directory.

#include "app/experiment/training.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "app/task/data_dir.h"
#include "app/task/demos.h"
#include "app/task/internal/yaml.h"
#include "app/task/io.h"
#include "app/task/progress.h"
#include "app/task/recording.h"
#include "app/task/run_config.h"
#include "app/task/scene_file.h"
#include "app/task/setup.h"
#include "app/task/task.h"
#include "app/task/worlds.h"
#include "base/printable.h"
#include "base/report.h"
#include "base/seeds.h"
#include "fsa/export.h"
#include "learn/checkpoint.h"
#include "learn/intervals.h"
#include "learn/trainer.h"
#include "media/media.h"

namespace agrl::experiment {

using task::AnnotateEpisode;
using task::CheckWritable;
using task::ConfigDifferences;
using task::ConfigYaml;
using task::DataPath;
using task::DemoFailures;
using task::DemoGeneration;
using task::GenerateDemos;
using task::InputError;
using task::MakeMdp;
using task::MakeTaskSetup;
using task::ParseScene;
using task::PredicatesJson;
using task::ProgressLine;
using task::ReadFile;
using task::ReadYaml;
using task::RefuseControlCharacters;
using task::RefuseLink;
using task::RowsMatrix;
using task::RunConfig;
using task::RunIdentity;
using task::RunRequest;
using task::SceneHash;
using task::SceneYaml;
using task::SetupOptions;
using task::ShowPreset;
using task::TakeOutputLock;
using task::Task;
using task::TaskSetup;
using task::TrainingDemoGeneration;
using task::WorldOf;
using task::WriteAutomatonPng;
using task::WriteFileAtomic;

namespace {

namespace fs = std::filesystem;

using Setup = TaskSetup;

// Demonstrations as transitions of the MDP. Ours: the Q-appended
// demonstrations (learn). The baseline: (s, a/limit, r_phi, s') with the
// progress bits b tracked along the demonstration (shaped-plus: b observed
// after s, and its bonuses in r).
std::vector<learn::DemoTransition> DemoTransitions(const Setup& s, const sim::DemoFile& f) {
  std::vector<learn::DemoTransition> out;
  const double limit = s.world->action_limit();
  if (!task::IsShaped(s.reward)) {
    for (const sim::DemoRecord& d : f.demos) {
      std::vector<learn::DemoTransition> one = learn::QAppendedDemo(
          *s.automaton, s.product, f.feature_names, d.observations, d.actions, d.features, limit);
      out.insert(out.end(), std::make_move_iterator(one.begin()),
                 std::make_move_iterator(one.end()));
    }
    return out;
  }
  const learn::ShapedOptions so = task::ShapedOptionsOf(s, s.product.gamma);
  std::vector<int> dist_index;
  for (const auto& r : so.regions)
    for (size_t i = 0; i < f.feature_names.size(); ++i)
      if (f.feature_names[i] == "dist_" + r) dist_index.push_back(static_cast<int>(i));
  std::vector<double> dist(dist_index.size());
  learn::ShapedProgress progress(so);
  for (const sim::DemoRecord& d : f.demos) {
    auto distances = [&](int t) {
      for (size_t i = 0; i < dist_index.size(); ++i) dist[i] = d.features(t, dist_index[i]);
      return dist.data();
    };
    // The observation of state k, with b as it stands when observe_progress.
    auto obs = [&](int k) {
      std::vector<float> v(static_cast<size_t>(d.observations.cols()));
      for (size_t j = 0; j < v.size(); ++j)
        v[j] = static_cast<float>(d.observations(k, static_cast<int>(j)));
      if (so.observe_progress)
        for (int i = 0; i < progress.regions(); ++i) v.push_back(progress.reached(i) ? 1.0f : 0.0f);
      return v;
    };
    progress.Reset(distances(0));
    for (int t = 0; t < d.length(); ++t) {
      learn::DemoTransition tr;
      tr.obs = obs(t);
      for (int j = 0; j < d.actions.cols(); ++j)
        tr.action.push_back(static_cast<float>(std::clamp(d.actions(t, j) / limit, -1.0, 1.0)));
      tr.terminal = d.q[static_cast<size_t>(t + 1)] == s.automaton->final_state();
      tr.reward = static_cast<float>(progress.Step(distances(t + 1), tr.terminal, false));
      tr.next_obs = obs(t + 1);
      out.push_back(std::move(tr));
      if (out.back().terminal) break;
    }
  }
  return out;
}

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

// Why an evaluation episode failed, as its video's last frames say it.
std::string FailureText(const Setup& s, const learn::EpisodeOutcome& o) {
  const auto& states = s.automaton->states();
  const bool known = o.q >= 0 && o.q < static_cast<int>(states.size());
  const std::string q = known ? states[static_cast<size_t>(o.q)].name : "?";
  if (o.q == s.automaton->trap_state())
    return "failed: the automaton's trap (what the task forbids)";
  if (o.terminated) return "failed: down on the table in " + q;
  return "failed: timeout after " + std::to_string(o.steps) + " steps in " + q +
         (known ? " (D_q: " +
                      s.automaton->GuardText(states[static_cast<size_t>(o.q)].reward_guard) + ")"
                : "");
}

// One evaluation episode to record: its seed, what the caption says, and
// (a failure) why it failed, shown over its last second.
struct EpisodeToRecord {
  uint64_t seed = 0;
  std::string caption, failure;
};

// Records evaluation episodes back to back as one annotated video (when
// `path` is not empty) and a filmstrip of the first one's automaton
// changes (when `filmstrip` is not); a progress line of the frames with
// `progress` (on a terminal).
void RecordEpisodes(Setup& s, const learn::Agent& agent, const std::vector<EpisodeToRecord>& eps,
                    const std::string& path, int hold_q = -1, const std::string& filmstrip = "",
                    bool progress = false) {
  media::RecorderOptions o;
  media::Recorder rec(*s.world, *s.automaton, o);
  if (!path.empty()) rec.Begin(path);
  std::vector<double> f(s.world->feature_names().size());
  ProgressLine line("frames", static_cast<long>(eps.size()) * (s.world->horizon() + 1),
                    progress && !path.empty() && base::Report().interactive());
  long done = 0;
  for (size_t e = 0; e < eps.size(); ++e) {
    // Two passes: the features first (for the robustness so far), then frames.
    std::vector<std::vector<double>> rows, states;
    learn::Evaluate(*s.mdp, agent, s.task.formula(), 1, eps[e].seed, hold_q,
                    [&](int, int, const learn::Mdp&) {
                      s.world->Features(f.data());
                      rows.push_back(f);
                      states.push_back(s.world->SaveState());
                    });
    std::vector<media::StepInfo> info =
        AnnotateEpisode(*s.automaton, s.task.formula(), s.world->feature_names(),
                        RowsMatrix(rows, static_cast<int>(f.size())));
    const size_t last_second = static_cast<size_t>(std::lround(1.0 / s.world->control_period()));
    for (size_t t = 0; t < states.size(); ++t) {
      s.world->RestoreState(states[t]);
      info[t].caption = eps[e].caption;
      if (!eps[e].failure.empty() && t + last_second >= states.size())
        info[t].caption += "\n" + eps[e].failure;
      if (!path.empty()) rec.Frame(*s.world, info[t]);
      if (e == 0 && !filmstrip.empty() &&
          (t == 0 || info[t].q != info[t - 1].q || t + 1 == states.size()))
        rec.AddFilmstripFrame(*s.world, info[t]);
      line.Update(++done);
    }
  }
  line.Done();
  if (!path.empty()) rec.Finish();
  if (!filmstrip.empty()) rec.WriteFilmstrip(filmstrip);
}

// What a training video shows of an evaluation (episode k seeded
// `seed` + k): its first success and its first failure when it has both,
// else its first episode.
std::vector<EpisodeToRecord> SuccessAndFailure(const Setup& s, const learn::EvalResult& r,
                                               uint64_t seed, const std::string& caption) {
  int success = -1, failure = -1;
  for (size_t k = 0; k < r.outcomes.size(); ++k) {
    if (r.outcomes[k].success && success < 0) success = static_cast<int>(k);
    if (!r.outcomes[k].success && failure < 0) failure = static_cast<int>(k);
  }
  std::vector<int> pick;
  if (success >= 0) pick.push_back(success);
  if (failure >= 0) pick.push_back(failure);
  if (pick.empty()) pick.push_back(0);
  std::vector<EpisodeToRecord> eps;
  const int n = std::max(1, r.episodes);
  for (int k : pick) {
    EpisodeToRecord e;
    e.seed = seed + static_cast<uint64_t>(k);
    const bool ok =
        k < static_cast<int>(r.outcomes.size()) && r.outcomes[static_cast<size_t>(k)].success;
    e.caption = caption + "\nepisode " + std::to_string(k + 1) + " of " + std::to_string(n) +
                (k < static_cast<int>(r.outcomes.size()) ? (ok ? ": success" : ": failure") : "");
    if (k < static_cast<int>(r.outcomes.size()) && !ok)
      e.failure = FailureText(s, r.outcomes[static_cast<size_t>(k)]);
    eps.push_back(std::move(e));
  }
  return eps;
}

// config.yaml's lines that say what the run is.
RunIdentity Identity(const Setup& s, const std::string& task_path, const std::string& preset,
                     uint64_t seed) {
  RunIdentity id;
  id.task_path = fs::absolute(task_path).lexically_normal().string();
  id.env = s.env_name;
  id.reward = s.reward;
  id.preset = preset;
  id.seed = seed;
  id.formula = s.task.formula().ToString();
  id.predicates = PredicatesJson(*s.task.predicates);
  id.scene_hash = SceneHash(SceneYaml(s.task.scene));
  return id;
}

// Refuses an --out that is a file, or that holds a run unless resuming.
void CheckRunDir(const TrainArgs& a) {
  if (a.task.empty()) throw InputError("error: train: --task is required");
  if (a.out.empty()) throw InputError("error: train: --out is required");
  RefuseControlCharacters(a.out, "--out");
  fs::path out(a.out);
  std::error_code fec;
  if (fs::exists(out, fec) && !fs::is_directory(out, fec))
    throw InputError("error: --out " + base::Printable(a.out) +
                     " is a file, expected a run directory");
  if (!a.resume) {
    std::string held;
    for (const char* f :
         {"config.yaml", "progress.csv", "demos.h5", "checkpoints/last.h5", "checkpoints/final.h5"})
      if (fs::exists(out / f, fec)) held += (held.empty() ? "" : ", ") + std::string(f);
    if (!held.empty())
      throw InputError("error: --out " + base::Printable(a.out) + " already holds a run (" + held +
                       "): pass --resume to continue it, or choose a new --out");
  }
}

// The options: the preset's values for this robot kind and demonstration
// setting (assets/presets.yaml), then --steps and --num-demos, then
// --config; each value checked where it is read.
RunConfig ResolveTrainingOptions(const TrainArgs& a, const TaskSetup& s) {
  RunRequest request;
  request.preset = a.preset;
  request.demos = !a.no_demos;
  request.shaped = task::IsShaped(a.reward);
  request.steps = a.steps;
  request.end_after = a.end_after;
  request.num_demos = a.n_demos;
  request.config = a.config;
  if (!a.no_demos && !a.demos.empty()) {
    try {
      request.demo_count = static_cast<int>(sim::ReadDemoFile(a.demos).demos.size());
    } catch (const sim::DemoFileError& e) {
      throw InputError(e);
    }
  }
  RunConfig rc = ResolveRunConfig(s.task, *s.automaton, request);
  if (!a.no_demos) {
    const int count = request.demo_count >= 0 ? request.demo_count : rc.num_demos;
    if (count < rc.few_demos_below)
      base::Note() << count << " demonstrations, fewer than few_demos_below (" << rc.few_demos_below
                   << "): the preset's settings for few demonstrations (--show-preset " << a.preset
                   << ", column 'few demos')\n";
  }
  return rc;
}

// The run directory with checkpoints/ and videos/, locked for this run.
void MakeRunDir(const TrainArgs& a, const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out / "checkpoints", ec);
  fs::create_directories(out / "videos", ec);
  if (ec || access(out.c_str(), W_OK) != 0)
    throw InputError("error: cannot create the run directory " + base::Printable(a.out) + ": " +
                     ec.message());
  // One writer per run directory: an advisory lock held until exit.
  {
    TakeOutputLock((out / ".lock").string(), "the run in " + a.out);
    for (const char* sub : {"checkpoints", "videos"}) RefuseLink((out / sub).string());
  }
}

// The run's demonstrations at `path`, made by the scripted demonstrator in
// the state-feedback style the preset says.
void GenerateRunDemos(const TaskSetup& s, const RunConfig& rc, uint64_t seed,
                      const std::string& path) {
  sim::SceneSpec demo_scene = s.task.scene;
  demo_scene.horizon = 100000;
  std::unique_ptr<sim::World> dw = WorldOf(demo_scene);
  // The paper's demonstrations last about 12 s, but an episode is
  // horizon / 20 Hz = 5 s, and a timed demonstration is not a function
  // of the state (it starts every leg at rest): demonstrations for
  // training use the state-feedback style, at a speed that finishes
  // well inside the horizon.
  DemoGeneration g = TrainingDemoGeneration(rc.demo, rc.demo_order, rc.num_demos, seed);
  media::InstallInterruptHandler();
  g.stop = [] { return media::Interrupted(); };
  g.out = path;
  g.progress = true;
  int dropped = 0;
  DemoFailures failures;
  sim::DemoFile f = GenerateDemos(s.task, *dw, *s.automaton, g, &dropped, &failures);
  // More than a tenth dropped: say why (as agrl demos generate does).
  const size_t tried = f.demos.size() + static_cast<size_t>(dropped);
  if (10 * static_cast<size_t>(dropped) > tried)
    base::Note() << "demonstrations: " << f.demos.size() << " of " << tried
                 << " satisfied the task; " << failures.Describe(*dw, g.config.max_steps);
  sim::WriteDemoFile(path, f);
}

// The demonstrations at `path` as transitions, checked against this world;
// notes when they are longer than an episode.
std::vector<learn::DemoTransition> ReadRunDemos(const TaskSetup& s, const std::string& path,
                                                const std::string& preset) {
  sim::DemoFile f;
  try {
    f = sim::ReadDemoFile(path);
  } catch (const sim::DemoFileError& e) {
    throw InputError(e);
  }
  if (f.env != s.env_name)
    throw InputError(path + ": error: demonstrations of the " + f.env + " world, training on " +
                     s.env_name);
  if (f.feature_names != s.world->feature_names() || f.demos.empty() ||
      f.demos[0].observations.cols() != s.world->observation_size())
    throw InputError(
        path +
        ": error: the demonstrations were recorded in another scene (their features or "
        "observations are not this world's): generate them for this task");
  std::vector<learn::DemoTransition> demos = DemoTransitions(s, f);
  // Longer than an episode: every transition is used (the observation
  // holds no time, so a step after the horizon is as good a lesson as one
  // before), but the policy learns their pace.
  int longer = 0, longest = 0;
  for (const auto& d : f.demos) {
    longer += d.length() > s.world->horizon();
    longest = std::max(longest, d.length());
  }
  if (longer > 0)
    base::Note() << base::Printable(path) << ": " << longer << " of " << f.demos.size()
                 << " demonstrations are longer than the horizon (" << s.world->horizon()
                 << " steps; the longest " << longest
                 << "): all their transitions are used, and the policy learns their pace\n";
  if (2 * longer > static_cast<int>(f.demos.size()))
    base::Note() << "  a policy at their pace may not finish within the horizon: `agrl demos "
                    "generate --preset "
                 << preset << "` makes the state-feedback demonstrations training uses\n";
  return demos;
}

// config.yaml, scene.yaml and the automaton beside the results; resuming,
// refuses a run made with other options. Returns config.yaml's text.
std::string WriteRunFiles(const TrainArgs& a, const TaskSetup& s, const RunConfig& resolved,
                          const fs::path& out, long long demo_transitions,
                          const std::string& scene_yaml) {
  const learn::TrainConfig& c = resolved.train;
  RunIdentity id = Identity(s, a.task, c.preset, c.seed);
  id.demos = a.no_demos        ? "none"
             : a.demos.empty() ? "generated " + std::to_string(resolved.num_demos)
                               : a.demos;
  id.demo_transitions = demo_transitions;
  const std::string cfg = ConfigYaml(id, resolved);
  if (a.resume) {
    std::string saved;
    try {
      saved = ReadFile((out / "config.yaml").string());
    } catch (const InputError&) {
      throw InputError("error: --resume: " + base::Printable(a.out) +
                       " has no config.yaml (nothing to resume)");
    }
    std::vector<std::string> diff = ConfigDifferences(saved, cfg);
    if (!diff.empty()) {
      std::string list;
      for (const std::string& d : diff) list += "\n  " + d;
      throw InputError("error: --resume: the run in " + base::Printable(a.out) +
                       " was made otherwise; pass the options it was " +
                       "made with (or start a new --out):" + list);
    }
  }
  WriteFileAtomic((out / "config.yaml").string(), cfg);
  WriteFileAtomic((out / "scene.yaml").string(), scene_yaml);
  WriteFileAtomic((out / "automaton.dot").string(), fsa::ToDot(*s.automaton));
  WriteFileAtomic((out / "automaton.json").string(), fsa::ToJson(*s.automaton));
  WriteAutomatonPng(*s.automaton, (out / "automaton.png").string());
  return cfg;
}

// Restores the trainer from checkpoints/last.h5 when it is this run's (its
// task and its recorded configuration, `cfg`) and returns progress.csv's
// rows up to it.
std::vector<learn::ProgressRow> ResumeTrainer(const TrainArgs& a, const TaskSetup& s,
                                              const fs::path& out, const std::string& cfg,
                                              learn::Trainer* trainer) {
  const std::string last_path = (out / "checkpoints" / "last.h5").string();
  learn::CheckpointMeta m;
  learn::TrainerSnapshot snap;
  snap.obs.resize(s.mdp->observation_size(), 0);
  snap.next_obs.resize(s.mdp->observation_size(), 0);
  snap.actions.resize(s.mdp->action_size(), 0);
  try {
    learn::LoadCheckpoint(last_path, &trainer->agent(), &m);
    learn::LoadTrainerSnapshot(last_path, &snap);
  } catch (const learn::CheckpointError& e) {
    throw InputError(std::string(e.what()) + " (--resume needs the run's checkpoints/last.h5)");
  }
  if (m.formula != s.task.formula().ToString() || m.obs_size != s.mdp->observation_size())
    throw InputError(last_path + ": error: the checkpoint is of another task (" + m.formula + ")");
  // A checkpoint resumes only the run it was written by: the configuration
  // it records (seed, preset, task, scene hash, every option) must be this
  // run's. One copied from another seed's run is refused.
  if (std::vector<std::string> diff = ConfigDifferences(m.config, cfg); !diff.empty()) {
    std::string list;
    for (size_t i = 0; i < diff.size() && i < 5; ++i) list += "\n  " + diff[i];
    throw InputError(base::Printable(last_path) +
                     ": error: the checkpoint was written by another run; the configuration "
                     "it records differs from this run's (checkpoint, then this run):" +
                     list);
  }
  trainer->Restore(snap);
  std::vector<learn::ProgressRow> rows =
      ReadProgressCsv((out / "progress.csv").string(), snap.env_steps);
  base::Note() << "resuming " << a.out << " at " << snap.env_steps << " env steps\n";
  return rows;
}

// The line training redraws after each evaluation: a bar, the steps, the
// rate, the ETA, the success and the robustness.
std::string TrainingLine(const learn::ProgressRow& r, long long total_steps, double rate) {
  char eta[32] = "--:--";
  if (rate > 0) {
    long long left = static_cast<long long>(
        std::max<double>(0, static_cast<double>(total_steps - r.env_steps) / rate));
    std::snprintf(eta, sizeof eta, "%lld:%02lld", left / 60, left % 60);
  }
  char line[256];
  int filled = static_cast<int>(30.0 * static_cast<double>(r.env_steps) /
                                static_cast<double>(std::max<long long>(1, total_steps)));
  std::snprintf(line, sizeof line,
                "[%-30s] %lld/%lld steps  %.0f steps/s  ETA %s  success %.2f  rho %.3f",
                std::string(static_cast<size_t>(std::clamp(filled, 0, 30)), '#').c_str(),
                r.env_steps, total_steps, rate, eta, r.eval.success_rate, r.eval.robustness_mean);
  return line;
}

// Trains to the end of the budget, writing progress.csv and
// checkpoints/last.h5 after every evaluation and a video every
// --video-every env steps, then checkpoints/final.h5; returns the last
// evaluation. InputError when interrupted or stopped (--stop-after): last.h5
// holds the run.
learn::EvalResult Train(const TrainArgs& a, TaskSetup& s, const fs::path& out,
                        const std::string& cfg, const std::string& scene_yaml,
                        learn::Trainer* trainer, std::vector<learn::ProgressRow>* rows) {
  const learn::TrainConfig& c = trainer->config();
  const bool tty = base::Report().interactive();
  std::string last_line;  // the status line shown last
  auto t0 = std::chrono::steady_clock::now();
  media::InstallInterruptHandler();
  learn::CheckpointMeta meta;
  meta.formula = s.task.formula().ToString();
  meta.env = s.env_name;
  meta.reward = a.reward;
  meta.obs_size = s.mdp->observation_size();
  meta.action_size = s.mdp->action_size();
  meta.action_limit = s.mdp->action_limit();
  meta.config = cfg;
  meta.scene = scene_yaml;
  long long next_video =
      a.video_every > 0 ? (trainer->env_steps() / a.video_every + 1) * a.video_every : 0;
  if (a.video_every > 0 && !a.resume) next_video = a.video_every;
  auto save = [&](const std::string& name, bool with_trainer) {
    meta.env_steps = trainer->env_steps();
    meta.episodes = trainer->episodes();
    learn::TrainerSnapshot snap;
    if (with_trainer) snap = trainer->Snapshot();
    learn::SaveCheckpoint((out / "checkpoints" / name).string(), trainer->agent(), meta,
                          with_trainer ? &snap : nullptr);
  };
  const long long start_steps = trainer->env_steps();
  auto stop = [&] {
    return media::Interrupted() || (a.stop_after > 0 && trainer->env_steps() >= a.stop_after);
  };
  learn::EvalResult last = trainer->Run(
      [&](const learn::ProgressRow& r) {
        rows->push_back(r);
        WriteFileAtomic((out / "progress.csv").string(), Csv(*rows));
        save("last.h5", true);
        double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        double rate = static_cast<double>(r.env_steps - start_steps) / std::max(secs, 1e-9);
        const std::string line = TrainingLine(r, c.total_steps, rate);
        if (tty) {
          base::Report().Status(line);
          last_line = line;
        } else {
          base::Note() << line << "\n";
        }
        if (a.video_every > 0 && r.env_steps >= next_video) {
          char name[64];
          std::snprintf(name, sizeof name, "eval_%08lld.mp4", r.env_steps);
          RecordEpisodes(
              s, trainer->agent(),
              SuccessAndFailure(s, r.eval, base::SeedFor(base::Stream::kEvaluation, c.seed),
                                "evaluation at " + std::to_string(r.env_steps) + " env steps"),
              (out / "videos" / name).string());
          next_video += a.video_every;
        }
      },
      stop);
  if (tty && !last_line.empty()) {  // the last line stays on the screen
    base::Report().Status("");
    base::Note() << last_line << "\n";
  }
  save("last.h5", true);
  if (trainer->env_steps() < c.total_steps) {
    throw InputError(std::string(media::Interrupted() ? "interrupted" : "stopped") + " at " +
                     std::to_string(trainer->env_steps()) +
                     " env steps: checkpoints/last.h5 holds the run; continue it "
                     "with the same command and --resume");
  }
  save("final.h5", false);
  return last;
}

}  // namespace

void RunTrain(const TrainArgs& a) {
  if (!a.show_preset.empty()) {
    base::Out() << ShowPreset(a.show_preset);
    return;
  }
  CheckRunDir(a);
  const fs::path out(a.out);
  SetupOptions so;
  so.env = a.env;
  so.reward = a.reward;
  auto s = MakeTaskSetup(a.task, so);
  RunConfig rc = ResolveTrainingOptions(a, *s);
  learn::TrainConfig& c = rc.train;
  c.seed = a.seed;
  s->product = rc.product;
  s->product.gamma = c.agent.gamma;  // the agent's float discount
  s->mdp = MakeMdp(*s, rc.gamma);
  MakeRunDir(a, out);
  // Demonstrations: the given file, or generated by the scripted demonstrator.
  std::vector<learn::DemoTransition> demos;
  if (!a.no_demos) {
    const std::string path = a.demos.empty() ? (out / "demos.h5").string() : a.demos;
    if (a.demos.empty() && !fs::exists(path)) GenerateRunDemos(*s, rc, a.seed, path);
    demos = ReadRunDemos(*s, path, c.preset);
  }
  const std::string scene_yaml = SceneYaml(s->task.scene, out.string());
  const std::string cfg =
      WriteRunFiles(a, *s, rc, out, static_cast<long long>(demos.size()), scene_yaml);

  learn::Trainer trainer(*s->mdp, s->task.formula(), c, std::move(demos));
  std::vector<learn::ProgressRow> rows;
  if (a.resume) rows = ResumeTrainer(a, *s, out, cfg, &trainer);
  const long long start_steps = trainer.env_steps();
  learn::EvalResult last = Train(a, *s, out, cfg, scene_yaml, &trainer, &rows);
  {
    // Episodes of their own (not the last evaluation's, which the last
    // periodic video shows): a success and a failure when there are both.
    const uint64_t final_seed = base::SeedFor(base::Stream::kFinalVideo, c.seed);
    learn::EvalResult fr =
        learn::Evaluate(*s->mdp, trainer.agent(), s->task.formula(), c.eval_episodes, final_seed);
    RecordEpisodes(
        *s, trainer.agent(),
        SuccessAndFailure(*s, fr, final_seed,
                          "final policy, " + std::to_string(trainer.env_steps()) + " env steps"),
        (out / "videos" / "final.mp4").string());
  }
  // Resumed at its end, the run evaluated nothing new: report its last evaluation.
  if (trainer.env_steps() == start_steps && !rows.empty()) last = rows.back().eval;
  base::Out() << "run " << base::Printable(a.out) << ": " << trainer.env_steps()
              << " env steps, success " << last.success_rate << ", steps to finish "
              << last.steps_to_finish_mean << ", robustness " << last.robustness_mean << " +- "
              << last.robustness_std << "\n";
}

void RunEval(const EvalArgs& a) {
  if (a.video_episode >= a.episodes)
    throw InputError("error: --video-episode " + std::to_string(a.video_episode) +
                     ": expected less than --episodes (" + std::to_string(a.episodes) + ")");
  const std::string& rec = a.episodes_to_record;
  if (!rec.empty() && rec != "success" && rec != "failure" && rec != "all") {
    char* end = nullptr;
    const long n = std::strtol(rec.c_str(), &end, 10);
    if (end == rec.c_str() || *end != '\0' || n < 1 || n > a.episodes)
      throw InputError("error: --episodes-to-record " + base::Printable(rec) +
                       ": expected success, failure, all or a number of episodes from 1 to " +
                       std::to_string(a.episodes) + " (--episodes)");
  }
  if (!rec.empty() && a.video.empty())
    throw InputError(
        "error: --episodes-to-record says which episodes --video records: give --video");
  std::vector<std::string> names;
  const bool held_out = a.eval_seed >= 0;
  const uint64_t first_scene =
      held_out ? base::SeedFor(base::Stream::kHeldOut, static_cast<uint64_t>(a.eval_seed))
               : base::SeedFor(base::Stream::kEvalCommand, a.seed);
  learn::EvalResult r = EvaluateRunDir(a.run, a.episodes, first_scene, a.hold_q, a.video, "",
                                       a.video_episode, &names, a.watcher, rec);
  // The failed episodes: where the automaton stopped and why.
  struct Failure {
    int episode, steps;
    std::string q, reason;
  };
  std::vector<Failure> failures;
  for (size_t e = 0; e < r.outcomes.size(); ++e) {
    const learn::EpisodeOutcome& o = r.outcomes[e];
    if (o.success) continue;
    std::string q =
        o.q >= 0 && o.q < static_cast<int>(names.size()) ? names[static_cast<size_t>(o.q)] : "?";
    failures.push_back({static_cast<int>(e), o.steps, q,
                        q == "trap"    ? "trap"
                        : o.terminated ? "terminated"
                                       : "timeout"});
  }
  if (a.json) {
    base::Out() << "{\"episodes\": " << r.episodes << ", \"scenes\": \""
                << (held_out ? "held-out" : "tuning") << "\", \"first_scene\": " << first_scene
                << ", \"success_rate\": " << fsa::JsonNumber(r.success_rate)
                << ", \"steps_to_finish_mean\": " << fsa::JsonNumber(r.steps_to_finish_mean)
                << ", \"robustness_mean\": " << fsa::JsonNumber(r.robustness_mean)
                << ", \"robustness_std\": " << fsa::JsonNumber(r.robustness_std)
                << ", \"failures\": [";
    for (size_t i = 0; i < failures.size(); ++i)
      base::Out() << (i ? ", " : "") << "{\"episode\": " << failures[i].episode
                  << ", \"steps\": " << failures[i].steps << ", \"q\": \"" << failures[i].q
                  << "\", \"reason\": \"" << failures[i].reason << "\"}";
    base::Out() << "]}\n";
  } else {
    long long successes = 0;
    for (const learn::EpisodeOutcome& o : r.outcomes) successes += o.success ? 1 : 0;
    const learn::Interval ci =
        learn::WilsonInterval(successes, static_cast<long long>(r.outcomes.size()));
    base::Out() << "episodes " << r.episodes << " ("
                << (held_out ? "held-out scenes, --eval-seed " + std::to_string(a.eval_seed)
                             : "tuning scenes, --seed " + std::to_string(a.seed))
                << ")\nsuccess rate " << r.success_rate << " (95 % interval "
                << std::lround(100 * ci.low) << "-" << std::lround(100 * ci.high) << " %)"
                << "\nsteps to finish " << r.steps_to_finish_mean << "\nrobustness "
                << r.robustness_mean << " +- " << r.robustness_std << "\n";
    for (const Failure& f : failures)
      base::Out() << "failed: episode " << f.episode << ", " << f.reason << " after " << f.steps
                  << " steps in " << f.q << " (--video-episode " << f.episode << " records it)\n";
  }
}

std::vector<learn::ProgressRow> ReadProgressCsv(const std::string& path, long long env_steps) {
  std::ifstream file(path);
  if (!file) throw InputError("error: cannot read " + path);
  std::stringstream text;
  text << file.rdbuf();
  return ParseProgressCsv(text.str(), path, env_steps);
}

std::vector<learn::ProgressRow> ParseProgressCsv(const std::string& text, const std::string& path,
                                                 long long env_steps) {
  std::istringstream in(text);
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
    if (v.size() != 11)
      throw InputError(path + ":" + std::to_string(n) + ": error: expected 11 fields");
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

RunFiles ReadRunFiles(const std::string& run_dir) {
  fs::path run(run_dir);
  std::string cfg_path = (run / "config.yaml").string();
  YAML::Node cfg;
  try {
    cfg = ReadYaml(cfg_path);
  } catch (const InputError& e) {
    throw InputError("error: " + base::Printable(run_dir) +
                         " is not a run directory (no readable config.yaml: " + e.what() + ")",
                     e.os_error());
  }
  RunFiles out;
  out.config_path = cfg_path;
  // The recorded predicates, as PredicatesJson writes a task's.
  if (const YAML::Node p = cfg["predicates"]; p && p.IsMap()) {
    out.predicates_json = "{";
    for (const auto& kv : p)
      out.predicates_json += (out.predicates_json.size() > 1 ? ", " : "") +
                             fsa::JsonString(kv.first.Scalar()) + ": " +
                             fsa::JsonString(kv.second.Scalar());
    out.predicates_json += "}";
  }
  try {
    if (cfg["formula"]) out.formula = cfg["formula"].as<std::string>();
    out.task = cfg["task"].as<std::string>();
    out.env = cfg["env"].as<std::string>();
    out.reward = cfg["reward"].as<std::string>();
  } catch (const YAML::Exception&) {
    throw InputError(cfg_path +
                     ": error: expected the keys task, env and reward (a config.yaml "
                     "that agrl train wrote)");
  }
  if (fs::exists(run / "scene.yaml")) {
    YAML::Node node = ReadYaml((run / "scene.yaml").string());
    out.scene = std::make_shared<sim::SceneSpec>(
        ParseScene(node, (run / "scene.yaml").string(), run.string()));
  }
  return out;
}

std::unique_ptr<learn::Agent> LoadRunAgent(const std::string& run_dir, fsa::Formula formula,
                                           int obs_size, int action_size) {
  learn::AgentConfig ac;
  auto agent = std::make_unique<learn::Agent>(obs_size, action_size, ac, 0);
  learn::CheckpointMeta meta;
  try {
    learn::LoadCheckpoint((fs::path(run_dir) / "checkpoints" / "final.h5").string(), agent.get(),
                          &meta, true);
  } catch (const learn::CheckpointError& e) {
    throw InputError(e);
  }
  if (meta.formula != formula.ToString() || meta.obs_size != obs_size)
    throw InputError("error: the checkpoint was trained on " + meta.formula + ", not this task");
  return agent;
}

learn::EvalResult EvaluateRunDir(const std::string& run_dir, int episodes, uint64_t first_scene,
                                 const std::string& hold_q, const std::string& video,
                                 const std::string& filmstrip, int video_episode,
                                 std::vector<std::string>* state_names, EvalWatcher* watcher,
                                 const std::string& record) {
  const RunFiles files = ReadRunFiles(run_dir);
  SetupOptions so;
  so.env = files.env;
  so.reward = files.reward;
  so.scene = files.scene.get();
  so.formula = files.formula;
  so.predicates_json = files.predicates_json;
  so.recorded_in = files.config_path;
  auto s = MakeTaskSetup(files.task, so);
  std::unique_ptr<learn::Agent> agent_ptr =
      LoadRunAgent(run_dir, s->task.formula(), s->mdp->observation_size(), s->mdp->action_size());
  const learn::Agent& agent = *agent_ptr;
  int hold = -1;
  if (!hold_q.empty()) {
    for (const auto& st : s->automaton->states())
      if (st.name == hold_q) hold = st.id;
    if (hold < 0) throw InputError("error: --hold-q " + hold_q + ": no such automaton state");
  }
  learn::EvalResult r;
  std::function<void(int, int, const learn::Mdp&)> on_step;
  if (watcher != nullptr) {
    watcher->Begin(*s, fs::path(run_dir).filename().string(), episodes);
    on_step = [watcher](int episode, int step, const learn::Mdp&) { watcher->Step(episode, step); };
  }
  r = learn::Evaluate(*s->mdp, agent, s->task.formula(), episodes, first_scene, hold, on_step);
  if (watcher != nullptr) {
    watcher->End();
    if (media::Interrupted()) throw InputError("interrupted");
  }
  if (!video.empty() || !filmstrip.empty()) {
    if (!video.empty()) CheckWritable(video);
    if (!filmstrip.empty()) CheckWritable(filmstrip);
    // Episode k has Evaluate()'s seed for it: the same episodes, recorded.
    std::vector<int> pick;
    const int n = static_cast<int>(r.outcomes.size());
    if (record.empty()) {
      pick = {video_episode};
    } else if (record == "success" || record == "failure") {
      for (int k = 0; k < n && pick.empty(); ++k)
        if (r.outcomes[static_cast<size_t>(k)].success == (record == "success")) pick = {k};
    } else {
      const int count = record == "all" ? n : std::min(n, std::atoi(record.c_str()));
      for (int k = 0; k < count; ++k) pick.push_back(k);
    }
    std::vector<EpisodeToRecord> eps;
    for (int k : pick) {
      EpisodeToRecord e;
      e.seed = first_scene + static_cast<uint64_t>(k);
      e.caption = "evaluation of " + fs::path(run_dir).filename().string() + "\nepisode " +
                  std::to_string(k + 1) + " of " + std::to_string(episodes);
      if (k < n) {
        const learn::EpisodeOutcome& o = r.outcomes[static_cast<size_t>(k)];
        e.caption += o.success ? ": success" : ": failure";
        if (!o.success) e.failure = FailureText(*s, o);
      }
      eps.push_back(std::move(e));
    }
    if (eps.empty())
      base::Note() << "no episode of the " << episodes << " was a " << record << ": "
                   << base::Printable(video) << " not written\n";
    else
      RecordEpisodes(*s, agent, eps, video, hold, filmstrip, true);
    if (!eps.empty() && !video.empty()) {
      // Numbered as the "failed: episode K" lines and --video-episode are.
      std::string which;
      for (int k : pick) {
        which += (which.empty() ? "" : ", ") + std::to_string(k);
        if (k < n)
          which += r.outcomes[static_cast<size_t>(k)].success ? " (success)" : " (failure)";
      }
      base::Note() << "wrote " << base::Printable(video) << ": episode"
                   << (pick.size() > 1 ? "s " : " ") << which << "\n";
    }
  }
  if (state_names != nullptr) {
    state_names->clear();
    for (const auto& st : s->automaton->states()) state_names->push_back(st.name);
  }
  return r;
}

}  // namespace agrl::experiment
