#pragma once
// The automaton over a trajectory: each state's letter, the automaton's
// state before and after reading it, and the atoms' robustness there. One
// runner for every reader of recorded states (demonstrations, videos,
// traces, the Python module).

#include <cstdint>
#include <span>
#include <vector>

#include "fsa/automaton.h"
#include "fsa/robustness.h"
#include "fsa/trace.h"

namespace agrl::fsa {

/// One state s_t of a trajectory, as the automaton reads it.
struct RunStep {
  int t = 0;                         ///< 0..n
  int from = 0;                      ///< q_{t-1}, the state before reading s_t (q0 at t = 0)
  int to = 0;                        ///< q_t = delta(q_{t-1}, letter)
  uint64_t letter = 0;               ///< bit i: atom i holds at s_t
  std::span<const double> atom_rho;  ///< each atom's robustness at s_t (AtomEvaluator's order)
};

/// Reads s_0..s_n of `trace` (its columns `atoms`' feature names, in that
/// order) from q0, calling `each(const RunStep&)` per state. The reward of
/// the step into s_t, t > 0, is a.Reward(step.from, step.atom_rho.data()).
/// Allocates its two row buffers once.
template <class Each>
void RunOver(const Automaton& a, const AtomEvaluator& atoms, const Trace& trace, Each&& each) {
  std::vector<double> row(static_cast<size_t>(trace.num_features()));
  std::vector<double> rho(atoms.num_atoms());  // Evaluate's documented size
  RunStep s;
  s.to = a.initial();
  s.atom_rho = rho;
  for (int t = 0; t < trace.num_steps(); ++t) {
    for (int f = 0; f < trace.num_features(); ++f) row[static_cast<size_t>(f)] = trace.at(t, f);
    atoms.Evaluate(row.data(), rho.data(), &s.letter);
    s.t = t;
    s.from = s.to;
    s.to = a.Step(s.from, s.letter);
    each(static_cast<const RunStep&>(s));
  }
}

/// A matrix of states (rows) and feature columns named `names`, as a trace
/// (a view: no copy; `features` must outlive it).
inline Trace TraceOf(const Eigen::MatrixXd& features, std::vector<std::string> names) {
  return Trace::View(std::move(names), features.data(), features.rows(), 1, features.rows());
}

/// The automaton's run over a trace: its letters, and its states q_0..q_n.
struct RunResult {
  std::vector<uint64_t> letters;
  std::vector<int> q;
  bool accepted = false;     ///< q_n is the final state
  int steps_to_accept = -1;  ///< the first t with q_t final, -1 if none
};
RunResult Run(const Automaton& a, const Trace& trace);

}  // namespace agrl::fsa
