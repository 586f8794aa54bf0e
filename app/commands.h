#pragma once
// The agrl subcommands. Each Register* adds its subcommands to the app; a
// subcommand's callback throws InputError for bad input.

#include "app/task/formulas.h"

namespace CLI {
class App;
}

namespace agrl::app {

/// `agrl fsa` and `agrl robustness`; `paint` draws `fsa --png` (in the front
/// binary, which has no renderer, it hands the command to agrl-full).
void RegisterFsaCommands(CLI::App* app, task::AutomatonPainter paint);

/// `agrl demos generate|info|import` and `agrl rollout`.
void RegisterSimCommands(CLI::App* app);

/// `agrl replay`, `agrl render`, `agrl filmstrip`.
void RegisterMediaCommands(CLI::App* app);

/// `agrl train`, `agrl eval`.
void RegisterLearnCommands(CLI::App* app);

/// `agrl teleop`, `agrl watch`.
void RegisterInteractiveCommands(CLI::App* app);

/// `agrl experiment`, `agrl plot`.
void RegisterExperimentCommands(CLI::App* app);

}  // namespace agrl::app
