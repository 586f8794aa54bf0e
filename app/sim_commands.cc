// agrl demos generate|info|import and agrl rollout: their options; the
// work is agrl::task's (app/task/demos.h).

#include <CLI/CLI.hpp>
#include <memory>

#include "app/cli_checks.h"
#include "app/command_table.h"
#include "app/commands.h"
#include "app/task/demos.h"
#include "app/task_option.h"

namespace agrl::app {

using task::GenerateArgs;
using task::RolloutArgs;
using task::RunGenerate;
using task::RunImport;
using task::RunInfo;
using task::RunRollout;

void RegisterSimCommands(CLI::App* app) {
  CLI::App* demos = app->add_subcommand("demos", Describe("demos"));
  demos->require_subcommand(1);
  auto g = std::make_shared<GenerateArgs>();
  CLI::App* gen = demos->add_subcommand("generate", "Scripted demonstrations of a task (HDF5)");
  gen->add_option("--task", g->task, "task file, or the name of one of agrl's tasks (task1)")
      ->required()
      ->transform(TaskFile());
  gen->add_option("--n", g->n,
                  "number of demonstrations to keep (default 50, with --preset its num_demos)")
      ->check(Count(1, 100000));
  gen->add_option("--out", g->out, "output .h5 file")->required();
  gen->add_option("--seed", g->seed,
                  "seed of the first demonstration; with --preset the training run's seed")
      ->check(Seed());
  gen->add_option("--preset", g->preset,
                  "the state-feedback demonstrations agrl train --preset NAME --seed S generates "
                  "(its demos.h5: the preset's demo_* options and count); without it the paper's "
                  "timed demonstrations of about 12 s");
  gen->add_option("--config", g->config,
                  "with --preset: the training run's --config file (its demo_* and num_demos keys "
                  "matter)");
  gen->add_option("--env", g->env, "arm or point (default: the task's)")
      ->check(CLI::IsMember({"arm", "point"}));
  gen->callback([g] { RunGenerate(*g); });

  auto info_path = std::make_shared<std::string>();
  auto info_json = std::make_shared<bool>(false);
  CLI::App* info = demos->add_subcommand("info", "Count, lengths and satisfaction of a demo file");
  info->add_option("file", *info_path, "demo file (.h5)")->required();
  info->add_flag("--json", *info_json, "print JSON");
  info->callback([info_path, info_json] { RunInfo(*info_path, *info_json); });

  auto imp = std::make_shared<std::array<std::string, 4>>();
  CLI::App* im = demos->add_subcommand("import", "Hand-made demonstrations from CSV to HDF5");
  im->add_option("csv", (*imp)[0], "CSV: demo, robot state, disks (world frame), action")
      ->required();
  im->add_option("--task", (*imp)[1], "task file, or the name of one of agrl's tasks (task1)")
      ->required()
      ->transform(TaskFile());
  im->add_option("--out", (*imp)[2], "output .h5 file")->required();
  im->add_option("--env", (*imp)[3], "arm or point (default: the task's)")
      ->check(CLI::IsMember({"arm", "point"}));
  im->callback([imp] { RunImport((*imp)[0], (*imp)[1], (*imp)[2], (*imp)[3]); });

  auto r = std::make_shared<RolloutArgs>();
  CLI::App* ro = app->add_subcommand("rollout", Describe("rollout"));
  ro->add_option("--task", r->task, "task file, or the name of one of agrl's tasks (task1)")
      ->required()
      ->transform(TaskFile());
  ro->add_option("--env", r->env, "arm or point")->check(CLI::IsMember({"arm", "point"}));
  ro->add_option("--policy", r->policy, "random or zero")->check(CLI::IsMember({"random", "zero"}));
  ro->add_option("--seed", r->seed, "episode seed")->check(Seed());
  ro->add_option("--csv", r->csv, "output CSV")->required();
  ro->callback([r] { RunRollout(*r); });
}

}  // namespace agrl::app
