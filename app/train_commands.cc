// agrl train and agrl eval: their options; the work is agrl::task's
// (app/experiment/training.h).

#include <CLI/CLI.hpp>
#include <memory>

#include "app/cli_checks.h"
#include "app/command_table.h"
#include "app/commands.h"
#include "app/experiment/training.h"
#include "app/live/eval_view.h"
#include "app/task_option.h"

namespace agrl::app {

using experiment::EvalArgs;
using experiment::RunEval;
using experiment::RunTrain;
using experiment::TrainArgs;

void RegisterLearnCommands(CLI::App* app) {
  auto t = std::make_shared<TrainArgs>();
  CLI::App* train = app->add_subcommand("train", Describe("train"));
  train
      ->add_option("--task", t->task,
                   "task file, or the name of one of agrl's tasks (task1); required")
      ->transform(TaskFile());
  train->add_option("--env", t->env, "arm or point (default: the task's)")
      ->check(CLI::IsMember({"arm", "point"}));
  train->add_option("--preset", t->preset,
                    "a preset of assets/presets.yaml: fast (the default) or paper");
  train->add_option("--show-preset", t->show_preset,
                    "print every option of this preset, per robot kind and with or without "
                    "demonstrations, and exit");
  train->add_option("--config", t->config,
                    "YAML overrides of the preset (any option --show-preset lists)");
  auto* demos = train->add_option("--demos", t->demos,
                                  "demonstrations (.h5); default: generate them (see --num-demos)");
  train->add_flag("--no-demos", t->no_demos, "train without demonstrations")->excludes(demos);
  train
      ->add_option("--reward", t->reward,
                   "fsa (ours), shaped (the paper's baseline) or shaped-plus (the baseline with "
                   "ours' success and progress bonuses and the regions it has reached observed)")
      ->check(CLI::IsMember({"fsa", "shaped", "shaped-plus"}));
  train
      ->add_option(
          "--num-demos", t->n_demos,
          "demonstrations to generate when --demos is not given (default: the preset's num_demos)")
      ->check(Count(1, 100000));
  train
      ->add_option("--steps", t->steps,
                   "env steps (default: the preset's total_steps, e.g. fast: 30,000 on the point "
                   "world, 150,000 on the arm, more for tasks of more than three visits)")
      ->check(Count(1, 10000000000LL));
  train
      ->add_option(
          "--end-after", t->end_after,
          "end the run, evaluated, after N env steps, with its whole budget's learning-rate "
          "and replay schedules: the first N steps of the full run")
      ->check(Count(1, 10000000000LL));
  train->add_option("--seed", t->seed, "seed")->check(Seed());
  train
      ->add_option("--video-every", t->video_every,
                   "an evaluation video every N env steps (0: the final one only)")
      ->check(Count(0, 10000000000LL));
  train->add_option("--out", t->out, "run directory (required)");
  train->add_flag("--resume", t->resume,
                  "continue the run in --out from checkpoints/last.h5, bit for bit");
  train
      ->add_option("--stop-after", t->stop_after,
                   "stop as if interrupted after N env steps (then --resume)")
      ->check(Count(1, 10000000000LL));
  train->callback([t] { RunTrain(*t); });

  struct EvalCommand {
    EvalArgs args;
    std::string view;
  };
  auto cmd = std::make_shared<EvalCommand>();
  EvalArgs* e = &cmd->args;
  CLI::App* ev = app->add_subcommand("eval", Describe("eval"));
  ev->add_option("run", e->run, "run directory")->required();
  ev->add_option("--episodes", e->episodes, "episodes")->check(Count(1, 100000));
  CLI::Option* tuning =
      ev->add_option("--seed", e->seed,
                     "the tuning scenes: episode i from world seed 700000 + S + i (the presets "
                     "were chosen on S = 0)")
          ->check(Seed());
  ev->add_option("--eval-seed", e->eval_seed,
                 "the held-out scenes of stream S instead (what agrl experiment reports; no "
                 "preset was chosen on them; S below 2^20)")
      ->check(Count(0, (1 << 20) - 1))
      ->excludes(tuning);
  ev->add_option("--hold-q", e->hold_q, "hold the automaton in this state (e.g. q1)");
  ev->add_option("--video", e->video,
                 "also record an episode (--video-episode, default 0) as a video");
  CLI::Option* which =
      ev->add_option("--video-episode", e->video_episode, "the episode --video records")
          ->check(Count(0, 99999));
  ev->add_option("--episodes-to-record", e->episodes_to_record,
                 "the episodes --video records, back to back: success (the first that "
                 "succeeds), failure (the first that fails), all, or N (the first N)")
      ->excludes(which);
  ev->add_flag("--json", e->json, "print JSON");
  ev->add_option("--view", cmd->view,
                 "watch the episodes live in the terminal: terminal (detected), kitty, sixel, "
                 "iterm, symbols or symbols-256");
  ev->callback([cmd] {
    std::unique_ptr<live::EvalView> view;
    if (!cmd->view.empty()) view = std::make_unique<live::EvalView>(cmd->view);
    cmd->args.watcher = view.get();
    RunEval(cmd->args);
  });
}

}  // namespace agrl::app
