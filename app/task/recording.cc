#include "app/task/recording.h"

#include "app/task/io.h"
#include "fsa/robustness.h"

namespace agrl::app {

std::vector<media::StepInfo> AnnotateEpisode(const fsa::Automaton& a, fsa::Formula phi,
                                             const std::vector<std::string>& names,
                                             const Eigen::MatrixXd& features) {
  fsa::AtomEvaluator atoms(a.atoms(), names);
  fsa::RobustnessEvaluator rob(phi, names);
  std::vector<double> prefix = rob.PrefixRobustness(fsa::Trace(names, features));
  std::vector<media::StepInfo> out;
  std::vector<double> row(static_cast<size_t>(features.cols())), rho(a.atoms().size() + 1);
  int q = a.initial();
  for (int t = 0; t < features.rows(); ++t) {
    for (int k = 0; k < features.cols(); ++k) row[k] = features(t, k);
    uint64_t letter = 0;
    atoms.Evaluate(row.data(), rho.data(), &letter);
    media::StepInfo s;
    s.step = t;
    s.reward = t > 0 ? a.Reward(q, rho.data(), 1.0) : 0.0;  // r_{t-1} = rho(s_t, D_{q_{t-1}})
    int next = a.Step(q, letter);
    s.from = t > 0 ? q : -1;
    s.to = t > 0 ? next : -1;
    q = next;
    s.q = q;
    s.robustness = prefix[t];
    s.atom_rho.assign(rho.begin(), rho.begin() + static_cast<long>(a.atoms().size()));
    out.push_back(std::move(s));
  }
  return out;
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

}  // namespace agrl::app
