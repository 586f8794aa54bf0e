// agrl experiment and agrl plot: their options; the work is agrl::task's
// (app/experiment/experiment.h).

#include <CLI/CLI.hpp>
#include <memory>

#include "app/cli_checks.h"
#include "app/command_table.h"
#include "app/commands.h"
#include "app/experiment/experiment.h"

namespace agrl::app {

using experiment::ExperimentArgs;
using experiment::RunExperiment;
using experiment::RunPlot;

void RegisterExperimentCommands(CLI::App* app) {
  auto a = std::make_shared<ExperimentArgs>();
  CLI::App* e = app->add_subcommand("experiment", Describe("experiment"));
  e->add_option(
       "--preset", a->preset,
       "quick (the default: the fast preset, 4 methods, 2 seeds, runs without demonstrations "
       "ended after the first 150k steps of their budget), full (the fast preset's whole budgets, "
       "4 methods, the 2 CRM ablations, shaped-plus and ours-no-bonus, 3 seeds) or paper (the "
       "paper preset: 1M steps, the arm with demonstrations 150k; 1 seed); the seeds from "
       "--first-seed")
      ->check(CLI::IsMember({"quick", "full", "paper"}));
  e->add_option("--tasks", a->tasks,
                "comma-separated tasks: 1 (in order), 2 (any order) or task files");
  e->add_option("--methods", a->methods,
                "comma-separated: ours, ours-no-demo, shaped-demo, shaped-no-demo, shaped-plus, "
                "shaped-plus-no-demo, ours-no-bonus, ours-no-demo-no-bonus, ours-crm, "
                "ours-no-crm, ours-no-demo-no-crm");
  e->add_option("--seeds", a->seeds, "seeds per (task, method)")->check(Count(1, 1000));
  e->add_option("--first-seed", a->first_seed,
                "the first run's training seed (default 3: the presets were chosen on 0-2)")
      ->check(Count(0, 100000));
  e->add_option("--eval-seed", a->eval_seed,
                "the held-out scenes' stream the final policies are evaluated on (default 0; "
                "no preset was chosen on any of them)")
      ->check(Count(0, (1 << 20) - 1));
  e->add_option("--jobs", a->jobs, "runs in parallel")->check(Count(1, 256));
  e->add_option("--env", a->env, "arm or point (default: the preset's)")
      ->check(CLI::IsMember({"arm", "point"}));
  e->add_option("--steps", a->steps, "env steps per run (default: the preset's)")
      ->check(Count(1, 10000000000LL));
  e->add_option("--episodes", a->episodes,
                "held-out evaluation trials per final policy (default 100; and 50 on the tuning "
                "scenes beside them)")
      ->check(Count(1, 100000));
  e->add_option("--out", a->out, "experiment directory")->required();
  e->add_flag("--resume", a->resume,
              "continue: skip finished runs and evaluations (options not given: those the "
              "experiment was made with); on an experiment submitted to Slurm, without "
              "--launcher: the state of its runs");
  e->add_option("--launcher", a->launcher,
                "local (default: --jobs runs at a time here) or slurm (a job array of the runs "
                "and an aggregate job after it, submitted with sbatch)")
      ->check(CLI::IsMember({"local", "slurm"}));
  e->add_option("--sbatch-args", a->sbatch_args,
                "slurm: more sbatch options for both jobs, e.g. \"--partition=long "
                "--time=4:00:00 --account=proj\" (after agrl's defaults: one CPU per run, a "
                "time limit from the run's budget)");
  e->add_flag("--dry-run", a->dry_run, "slurm: write and print the scripts, submit nothing");
  e->add_flag("--aggregate", a->aggregate,
              "train nothing: evaluate, plot and report the runs that finished, list the others "
              "(what the Slurm aggregate job runs)");
  e->callback([a] { RunExperiment(*a); });

  auto runs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  CLI::App* p = app->add_subcommand("plot", Describe("plot"));
  p->add_option("runs", *runs, "run directories")->required();
  p->add_option("--out", *out, "figure (.png or .svg; the .csv and .gp are written beside it)")
      ->required();
  p->callback([runs, out] { RunPlot(*runs, *out); });
}

}  // namespace agrl::app
