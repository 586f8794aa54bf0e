#pragma once
// The recorder's command-line flags, shared by the commands that record.

#include "app/task/recording.h"

namespace CLI {
class App;
}

namespace agrl::app {

/// --size, --camera and --fps into `flags`.
void AddRecorderFlags(CLI::App* cmd, task::RecorderFlags* flags);

}  // namespace agrl::app
