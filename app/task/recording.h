#pragma once
// What the recording commands and training share: per-step overlay values
// of an episode, and the automaton picture.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "fsa/automaton.h"
#include "media/media.h"

namespace agrl::app {

/// q, the edge taken, the reward r_{t-1} = rho(s_t, D_{q_{t-1}}), the
/// robustness so far and each atom's robustness, for every state.
std::vector<media::StepInfo> AnnotateEpisode(const fsa::Automaton& a, fsa::Formula phi,
                                             const std::vector<std::string>& names,
                                             const Eigen::MatrixXd& features);

/// The automaton picture (`agrl fsa --png`, a run's automaton.png).
void WriteAutomatonPng(const fsa::Automaton& a, const std::string& path);

}  // namespace agrl::app
