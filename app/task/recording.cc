#include "app/task/recording.h"

#include "app/task/io.h"
#include "fsa/robustness.h"
#include "fsa/run.h"

namespace agrl::task {

namespace {

// The automaton over the episode; `each(t, info)` for every step with the
// robustness so far left at 0 (the caller fills it).
template <class Each>
void RunEpisode(const fsa::Automaton& a, const std::vector<std::string>& names,
                const Eigen::MatrixXd& features, Each each) {
  fsa::AtomEvaluator atoms(a.atoms(), names);
  fsa::RunOver(a, atoms, fsa::TraceOf(features, names), [&](const fsa::RunStep& r) {
    media::StepInfo s;
    s.step = r.t;
    // r_{t-1} = rho(s_t, D_{q_{t-1}})
    s.reward = r.t > 0 ? a.Reward(r.from, r.atom_rho.data(), 1.0) : 0.0;
    s.from = r.t > 0 ? r.from : -1;
    s.to = r.t > 0 ? r.to : -1;
    s.q = r.to;
    s.atom_rho.assign(r.atom_rho.begin(), r.atom_rho.end());
    each(r.t, std::move(s));
  });
}

}  // namespace

std::vector<media::StepInfo> AnnotateEpisode(const fsa::Automaton& a, fsa::Formula phi,
                                             const std::vector<std::string>& names,
                                             const Eigen::MatrixXd& features) {
  fsa::RobustnessEvaluator rob(phi, names);
  std::vector<double> prefix = rob.PrefixRobustness(fsa::Trace(names, features));
  std::vector<media::StepInfo> out;
  out.reserve(static_cast<size_t>(features.rows()));
  RunEpisode(a, names, features, [&](int t, media::StepInfo s) {
    s.robustness = prefix[static_cast<size_t>(t)];
    out.push_back(std::move(s));
  });
  return out;
}

media::StepInfo AnnotateLastStep(const fsa::Automaton& a, fsa::Formula phi,
                                 const std::vector<std::string>& names,
                                 const Eigen::MatrixXd& features) {
  media::StepInfo last;
  RunEpisode(a, names, features, [&](int, media::StepInfo s) { last = std::move(s); });
  fsa::RobustnessEvaluator rob(phi, names);
  last.robustness = rob.Robustness(fsa::Trace(names, features));
  return last;
}

Eigen::MatrixXd RowsMatrix(const std::vector<std::vector<double>>& rows, int cols) {
  Eigen::MatrixXd m(static_cast<int>(rows.size()), cols);
  for (size_t i = 0; i < rows.size(); ++i)
    for (int k = 0; k < cols; ++k) m(static_cast<int>(i), k) = rows[i][static_cast<size_t>(k)];
  return m;
}

void WriteAutomatonPng(const fsa::Automaton& a, const std::string& path) {
  CheckWritable(path);
  try {
    media::WritePng(path, media::AutomatonImage(a, 640, 360, a.initial()));
  } catch (const media::MediaError& e) {
    throw InputError(std::string("error: ") + e.what());
  }
}

}  // namespace agrl::task
