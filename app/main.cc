// agrl-full: every agrl command. Users type `agrl` (app/front.cc), which
// runs the light commands itself and hands the others here; see README.md.

#include <CLI/CLI.hpp>
#include <iostream>

#include "app/command_table.h"
#include "app/commands.h"
#include "app/task/io.h"
#include "app/task/recording.h"
#include "fsa/automaton.h"
#include "media/media.h"

int main(int argc, char** argv) {
  CLI::App app{agrl::app::kDescription};
  app.require_subcommand(1);
  app.set_version_flag("--version", agrl::app::kVersion);
  agrl::app::RegisterFsaCommands(&app, &agrl::app::WriteAutomatonPng);
  agrl::app::RegisterSimCommands(&app);
  agrl::app::RegisterMediaCommands(&app);
  agrl::app::RegisterLearnCommands(&app);
  agrl::app::RegisterInteractiveCommands(&app);
  agrl::app::RegisterExperimentCommands(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;  // bad command line is bad input
  } catch (const agrl::app::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const agrl::media::MediaError& e) {
    std::cerr << "error: " << e.what() << "\n";  // a camera the scene does not name, a size
    return 2;
  } catch (const agrl::fsa::AutomatonError& e) {
    std::cerr << "error: " << e.what() << "\n";  // the formula is bad input
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "agrl: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
