#pragma once
// --task, as every command that takes one reads it: a path, or the name of
// one of agrl's own tasks (task1, task2, ...), resolved as the Python
// module resolves it (task::ResolveTaskFile).

#include <CLI/CLI.hpp>
#include <string>

#include "app/task/data_dir.h"

namespace agrl::app {

/// Resolves the value in place; a name that is neither a file nor one of
/// agrl's tasks stops the parse with task::InputError (exit 2).
inline CLI::Validator TaskFile() {
  return CLI::Validator(
      [](std::string& v) {
        v = task::ResolveTaskFile(v);
        return std::string();
      },
      "TASK");
}

}  // namespace agrl::app
