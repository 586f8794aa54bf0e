#include "fsa/run.h"

namespace agrl::fsa {

RunResult Run(const Automaton& a, const Trace& trace) {
  AtomEvaluator atoms(a.atoms(), trace.names());
  RunResult r;
  r.letters.reserve(static_cast<size_t>(trace.num_steps()));
  r.q.reserve(static_cast<size_t>(trace.num_steps()));
  RunOver(a, atoms, trace, [&](const RunStep& s) {
    r.letters.push_back(s.letter);
    r.q.push_back(s.to);
    if (r.steps_to_accept < 0 && s.to == a.final_state()) r.steps_to_accept = s.t;
  });
  r.accepted = !r.q.empty() && r.q.back() == a.final_state();
  return r;
}

}  // namespace agrl::fsa
