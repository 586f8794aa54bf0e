#pragma once
// Shared by the commands that record: per-step overlay values of an
// episode, and the recorder's command-line flags.

#include <string>
#include <vector>

#include "fsa/automaton.h"
#include "media/media.h"

namespace CLI {
class App;
}

namespace agrl::app {

/// q, the edge taken, the reward r_{t-1} = rho(s_t, D_{q_{t-1}}), the
/// robustness so far and each atom's robustness, for every state.
std::vector<media::StepInfo> AnnotateEpisode(const fsa::Automaton& a, fsa::Formula phi,
                                             const std::vector<std::string>& names,
                                             const Eigen::MatrixXd& features);

struct RecorderFlags {
  std::string size = "960x480";
  std::string camera = "iso";
  int fps = 20;
  void Add(CLI::App* cmd);
  /// InputError for a bad size or camera (before anything is rendered).
  media::RecorderOptions Options() const;
};

/// `agrl fsa --png`: the automaton picture.
void WriteAutomatonPng(const fsa::Automaton& a, const std::string& path);

}  // namespace agrl::app
