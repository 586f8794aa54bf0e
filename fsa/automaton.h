#pragma once
// The minimal complete DFA of a co-safe formula (docs/task_language.md, "The
// automaton"): it reads a trajectory one state (one letter of 2^AP) at a
// time; after s_0..s_t it is in q_t, accepting iff s_0..s_t |= phi.
//
// Built by symbolic progression (formula derivatives on BDDs over the
// atoms, ACI-normalised residuals) and Moore minimisation; guards are
// minimal sums of products, D_q the reward guard of each state.

#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/error.h"
#include "fsa/formula.h"
#include "fsa/guard.h"

namespace agrl::fsa {

/// Why a formula has no automaton: it is outside the co-safe fragment, or
/// has more atoms than letters can hold.
std::string CoSafeProblem(Formula phi);  ///< empty when phi is fine

struct AutomatonState {
  int id = 0;
  std::string name;  ///< "q0", "q1", ..., "qf", "trap"
  bool initial = false;
  bool accepting = false;
  bool trap = false;
  /// D_q: OR of the guards of edges to other, non-trap states (minimal SOP).
  Sop reward_guard;
};

struct AutomatonEdge {
  int from = 0;
  int to = 0;
  Sop guard;  ///< the letters that move `from` to `to`; guards out of a state partition 2^AP
};

/// A formula whose automaton cannot be built: outside the co-safe fragment,
/// too many atoms, or more states than the limit.
class AutomatonError : public base::Error {
 public:
  explicit AutomatonError(const std::string& message) : base::Error(message, 0, 2, "error: ") {}
};

class Automaton {
 public:
  /// Maximum number of atoms (letters are 64-bit masks).
  static constexpr int kMaxAtoms = 64;

  /// The default bound on the states explored before minimisation.
  static constexpr int kDefaultMaxStates = 10000;

  /// Builds A_phi. AutomatonError when phi is not co-safe (CoSafeProblem)
  /// or the construction explores more than max_states states.
  static Automaton Build(Formula phi, int max_states = kDefaultMaxStates);

  Formula formula() const { return formula_; }
  /// AP in order of first appearance; atom i is bit i of a letter.
  const std::vector<Formula>& atoms() const { return atoms_; }
  /// Display names of the atoms (predicate names or comparison text).
  const std::vector<std::string>& atom_names() const { return atom_names_; }

  /// States by id: q0 = 0, then BFS order (q1, q2, ...), then qf, then trap.
  const std::vector<AutomatonState>& states() const { return states_; }
  /// Edges (self-loops included), grouped by source in id order, targets in
  /// order of the smallest letter that reaches them.
  const std::vector<AutomatonEdge>& edges() const { return edges_; }
  int num_states() const { return static_cast<int>(states_.size()); }
  int initial() const { return 0; }
  int final_state() const { return final_; }  ///< -1 when phi is unsatisfiable
  int trap_state() const { return trap_; }    ///< -1 when there is none
  /// False when some guard had more than kExactSupport atoms and may not be minimal.
  bool guards_minimal() const { return guards_minimal_; }

  /// delta(q, letter). No allocation.
  int Step(int q, uint64_t letter) const;
  /// q_t for t = 0..n-1 (q_t after reading letters[0..t]) from q0.
  std::vector<int> Run(std::span<const uint64_t> letters) const;
  /// The first t with q_t == qf, or -1 if the run never accepts.
  int FirstAccept(std::span<const uint64_t> letters) const;

  /// The guard of q -> q' (false when there is no such edge).
  Sop Guard(int from, int to) const;
  /// Text of a guard over this automaton's atom names.
  std::string GuardText(const Sop& sop) const { return SopToString(sop, atom_names_); }
  /// rho(s, D_q) from the atoms' robustness at s (atom_rho[i] for atom i),
  /// with finite rho_max (docs/task_language.md: the reward).
  double Reward(int q, const double* atom_rho, double rho_max = 1.0) const {
    return SopRobustness(states_[q].reward_guard, atom_rho, rho_max);
  }

 private:
  struct StepNode {
    uint8_t var;
    int lo, hi;  // >= 0: node index in step_nodes_; < 0: ~state
  };

  Formula formula_;
  std::vector<Formula> atoms_;
  std::vector<std::string> atom_names_;
  std::vector<AutomatonState> states_;
  std::vector<AutomatonEdge> edges_;
  std::vector<int> step_root_;  // per state
  std::vector<StepNode> step_nodes_;
  int final_ = -1, trap_ = -1;
  bool guards_minimal_ = true;
};

}  // namespace agrl::fsa
