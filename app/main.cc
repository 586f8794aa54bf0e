// agrl-full: every agrl command. Users type `agrl` (app/front.cc), which
// runs the light commands itself and hands the others here; see README.md.

#include <CLI/CLI.hpp>

#include "app/cli_main.h"
#include "app/command_table.h"
#include "app/commands.h"
#include "app/task/recording.h"

int main(int argc, char** argv) {
  CLI::App app{agrl::app::kDescription};
  app.require_subcommand(1);
  app.set_version_flag("--version", agrl::app::kVersion);
  agrl::app::RegisterFsaCommands(&app, &agrl::task::WriteAutomatonPng);
  agrl::app::RegisterSimCommands(&app);
  agrl::app::RegisterMediaCommands(&app);
  agrl::app::RegisterLearnCommands(&app);
  agrl::app::RegisterInteractiveCommands(&app);
  agrl::app::RegisterExperimentCommands(&app);
  return agrl::app::ParseAndRun(app, argc, argv);
}
