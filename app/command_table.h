#pragma once
// Every top-level agrl command with its one line of help, in the order of
// `agrl --help`. Two binaries share it: `agrl`, the front, which runs the
// light commands itself and starts without physics, rendering, video or
// HDF5; and `agrl-full`, which runs every command and to which the front
// hands the others (app/front.cc).

#include <string_view>

namespace agrl::app {

struct CommandInfo {
  const char* name;
  const char* description;
  bool light;  // the front runs it (it needs fsa and yaml-cpp only)
};

inline constexpr CommandInfo kCommands[] = {
    {"fsa", "Build the minimal automaton of a task formula; print its states, guards and D_q",
     true},
    {"robustness", "Robustness, Boolean verdict and automaton run of a formula on a CSV trace",
     true},
    {"demos", "Generate, inspect and import demonstrations", false},
    {"rollout", "One episode's features per step, as CSV", false},
    {"replay", "Annotated video of recorded demonstrations", false},
    {"filmstrip", "The frames where the automaton changes state, with it (PNG)", false},
    {"render", "One annotated frame of a reset scene (PNG)", false},
    {"train",
     "Train a policy: behaviour cloning, then DDPG (paper) or TD3 (fast) with a demonstration "
     "buffer",
     false},
    {"eval", "Evaluate a trained policy from q0 (or with q held)", false},
    {"teleop",
     "Record demonstrations by driving the gripper from the keyboard, live in the terminal", false},
    {"watch", "A live dashboard of a training run or an experiment in the terminal (read-only)",
     false},
    {"experiment", "The paper's comparison: runs, figures, table, videos, report", false},
    {"plot", "Learning curves (robustness mean +- std) of any set of runs", false},
};

inline constexpr const char* kDescription =
    "agrl: automata-guided reinforcement learning from demonstrations";
// The version CMake's project() declares (the Python package and the .deb
// carry the same one).
#ifndef AGRL_VERSION
#error "AGRL_VERSION is not defined: agrl is built with CMake, which defines it"
#endif
inline constexpr const char* kVersion = "agrl " AGRL_VERSION;

/// The command's line of help; the table has every command (a name it does
/// not hold is a programming error, caught by the tests of `--help`).
constexpr const char* Describe(std::string_view name) {
  for (const CommandInfo& c : kCommands)
    if (name == c.name) return c.description;
  return "";
}

/// The top-level command `name` names, or nullptr.
constexpr const CommandInfo* FindCommand(std::string_view name) {
  for (const CommandInfo& c : kCommands)
    if (name == c.name) return &c;
  return nullptr;
}

}  // namespace agrl::app
