// agrl teleop and agrl watch: their options; the work is agrl::task's
// (app/live/teleop.h, app/live/watch.h).

#include <CLI/CLI.hpp>
#include <memory>

#include "app/cli_checks.h"
#include "app/command_table.h"
#include "app/commands.h"
#include "app/live/teleop.h"
#include "app/live/watch.h"
#include "app/task_option.h"

namespace agrl::app {

using live::RunTeleop;
using live::RunWatch;
using live::TeleopArgs;
using live::WatchArgs;

void RegisterInteractiveCommands(CLI::App* app) {
  auto t = std::make_shared<TeleopArgs>();
  CLI::App* cmd = app->add_subcommand("teleop", Describe("teleop"));
  cmd->add_option("--task", t->task, "task file, or the name of one of agrl's tasks (task1)")
      ->required()
      ->transform(TaskFile());
  cmd->add_option("--env", t->env, "arm or point (default: the task's)")
      ->check(CLI::IsMember({"arm", "point"}));
  cmd->add_option("--out", t->out, "demo file (.h5), written after every kept demonstration")
      ->required();
  cmd->add_flag("--append", t->append, "add to an existing demo file of the same task and scene");
  cmd->add_option("--keys", t->keys,
                  "replay a key log (STEP KEY per line) without a terminal; the log's seed, "
                  "max steps and jog speed are used");
  cmd->add_option("--seed", t->seed, "seed of the first scene (scene k: seed + k)")->check(Seed());
  cmd->add_option("--max-steps", t->max_steps, "control steps per demonstration (600: 30 s)")
      ->check(Count(1, 100000));
  cmd->add_option("--jog", t->jog, "starting jog speed, m/s (+/- change it)")
      ->check(CLI::Range(0.02, 1.0));
  cmd->add_option("--speed", t->speed, "time factor: 0.5 is slow motion")
      ->check(CLI::Range(0.05, 4.0));
  auto* view =
      cmd->add_option("--view", t->view, "auto, kitty, sixel, iterm, symbols, symbols-256 or none");
  cmd->callback([t, view] {
    t->view_given = view->count() > 0;
    RunTeleop(*t);
  });

  auto w = std::make_shared<WatchArgs>();
  CLI::App* watch = app->add_subcommand("watch", Describe("watch"));
  watch->add_option("dir", w->dir, "run directory or experiment directory")->required();
  watch->add_option("--view", w->view,
                    "how the latest evaluation frame is drawn: auto, kitty, sixel, iterm, "
                    "symbols, symbols-256 or none");
  watch->add_flag("--once", w->once, "print one screen to stdout and exit (no terminal needed)");
  watch->add_option("--interval", w->interval, "seconds between looks at progress.csv")
      ->check(CLI::Range(0.05, 60.0));
  watch->callback([w] { RunWatch(*w); });
}

}  // namespace agrl::app
