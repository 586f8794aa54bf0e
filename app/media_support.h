#pragma once
// The recorder's command-line flags, shared by the commands that record
// (the rest they share is app/task/recording.h).

#include <string>
#include <vector>

#include "fsa/automaton.h"
#include "app/task/recording.h"
#include "media/media.h"

namespace CLI {
class App;
}

namespace agrl::app {

struct RecorderFlags {
  std::string size = "960x480";
  std::string camera = "iso";
  int fps = 20;
  void Add(CLI::App* cmd);
  /// InputError for a bad size or camera (before anything is rendered).
  media::RecorderOptions Options() const;
};

}  // namespace agrl::app
