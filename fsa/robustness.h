#pragma once
// Quantitative (robustness) and Boolean semantics of scTLTL on a finite
// trace, as tabulated in docs/task_language.md: windows (i, j), closed intervals,
// the left operand of U/T judged on the window that ends where the right
// operand starts, empty min = +rho_max, empty max = -rho_max.
//
// Cost: one backward pass per operator, O(|phi| n), when every left operand
// of U/T is a state formula; O(|phi| n^2) otherwise. Buffers are reused
// across calls, so evaluating traces of one length allocates only once.

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fsa/formula.h"
#include "fsa/parse.h"
#include "fsa/trace.h"

namespace agrl::fsa {

struct RobustnessOptions {
  /// Robustness of `true`; the empty min. +infinity by default (the reward
  /// uses a finite value, see Automaton).
  double rho_max = std::numeric_limits<double>::infinity();
};

/// Errors for feature uses that `available` does not provide, each located
/// in the formula or predicate that uses it.
std::vector<Diagnostic> CheckFeatures(const std::vector<FeatureUse>& uses,
                                      const std::vector<std::string>& available);

/// Evaluates one formula on traces whose columns are `feature_names`.
/// Every feature the formula uses must be among them and every predicate
/// must have a definition (checked: a violation is a bug in the caller).
class RobustnessEvaluator {
 public:
  RobustnessEvaluator(Formula phi, const std::vector<std::string>& feature_names,
                      RobustnessOptions options = {});
  ~RobustnessEvaluator();
  RobustnessEvaluator(RobustnessEvaluator&&) noexcept;
  RobustnessEvaluator& operator=(RobustnessEvaluator&&) noexcept;

  /// rho(phi, 0, n) for a trace s_0..s_n (n + 1 >= 1 rows).
  double Robustness(const Trace& trace);
  /// rho(phi, i, n) for i = 0..n; valid until the next call.
  std::span<const double> Signal(const Trace& trace);
  /// (0, n) |= phi under the Boolean semantics.
  bool Satisfied(const Trace& trace);
  /// rho(phi, 0, t) for t = 0..n: the robustness of each prefix, "so far".
  /// O(|phi| n^2) time; memory O(|phi|) beyond the trace when every U/T left
  /// operand is a state formula (each prefix streamed), else O(|phi| n^2).
  std::vector<double> PrefixRobustness(const Trace& trace);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Evaluates the atoms of an automaton (predicates, comparisons) at single
/// states given as feature vectors: per-step rewards and automaton inputs.
/// No allocation after construction.
class AtomEvaluator {
 public:
  /// `atoms` must be kPredicate (with definition) or kCompare formulas;
  /// their features must be among `feature_names`.
  AtomEvaluator(const std::vector<Formula>& atoms, const std::vector<std::string>& feature_names);
  ~AtomEvaluator();
  AtomEvaluator(AtomEvaluator&&) noexcept;
  AtomEvaluator& operator=(AtomEvaluator&&) noexcept;

  size_t num_atoms() const;
  /// rho of each atom at the state (size num_atoms()) and the state's letter:
  /// bit i set when atom i holds (Boolean semantics). Up to 64 atoms.
  void Evaluate(const double* features, double* rho, uint64_t* letter) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace agrl::fsa
