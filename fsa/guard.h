#pragma once
// Edge guards: Boolean functions over the automaton's atoms written as sums
// of products. Atom i is bit i of a letter (a valuation in 2^AP).

#include <cstdint>
#include <string>
#include <vector>

#include "fsa/formula.h"

namespace agrl::fsa {

/// A product of literals: atom i appears when bit i of `care` is set, as
/// itself when bit i of `value` is set and negated otherwise.
struct Cube {
  uint64_t care = 0;
  uint64_t value = 0;  ///< subset of care
  bool Contains(uint64_t letter) const { return (letter & care) == value; }
  int num_literals() const { return __builtin_popcountll(care); }
  friend bool operator==(const Cube&, const Cube&) = default;
};

/// A sum of products. Empty: false. One cube with care == 0: true.
using Sop = std::vector<Cube>;

inline bool SopContains(const Sop& sop, uint64_t letter) {
  for (const Cube& c : sop)
    if (c.Contains(letter)) return true;
  return false;
}

/// "red & !green | blue"; "true" / "false" for the constants. Literals in
/// atom order, products in the order of the Sop.
std::string SopToString(const Sop& sop, const std::vector<std::string>& atom_names);

/// The same as a formula over the given atoms.
Formula SopToFormula(const Sop& sop, const std::vector<Formula>& atoms);

/// Robustness of a guard at one state from its atoms' robustness values:
/// max over products of min over literals (a negated literal is -rho);
/// `true` is rho_max, `false` is -rho_max.
double SopRobustness(const Sop& sop, const double* atom_rho, double rho_max);

struct MinimizeResult {
  Sop sop;
  bool exact = true;  ///< false when the result may not be a minimum cover
};

/// A minimal sum of products (fewest products, then fewest literals; all
/// products prime) for the union of `cubes`. Exact when the function's
/// support has at most kExactSupport atoms; beyond that the result is prime
/// and irredundant but maybe not minimum. Deterministic; products sorted.
MinimizeResult MinimizeCubes(const std::vector<Cube>& cubes);

/// Support size up to which MinimizeCubes is exact.
inline constexpr int kExactSupport = 12;

/// Sorts products: fewer literals first, then by literals in atom order
/// (positive before negative, present before absent).
void SortSop(Sop* sop);

}  // namespace agrl::fsa
