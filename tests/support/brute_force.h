#pragma once
// Test oracles: the robustness and Boolean semantics of docs/task_language.md
// written as the definitions read (window recursion with memoisation only),
// and seeded generators of random formulas and traces.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "fsa/formula.h"
#include "fsa/parse.h"
#include "fsa/trace.h"

namespace agrl::testing {

/// rho(phi, 0, n) by the table's definitions; O(n^3) per operator.
double BruteRobustness(fsa::Formula phi, const fsa::Trace& trace, double rho_max);
/// rho(phi, i, j) for one window.
double BruteRobustnessWindow(fsa::Formula phi, const fsa::Trace& trace, int i, int j,
                             double rho_max);
/// (0, n) |= phi by the table's Boolean definitions.
bool BruteSatisfied(fsa::Formula phi, const fsa::Trace& trace);

/// Four predicates a..d defined as "xa > 0" .. "xd > 0" over features xa..xd.
struct RandomWorld {
  fsa::PredicateTable predicates;
  std::vector<fsa::Formula> atoms;    // a, b, c, d (with definitions)
  std::vector<std::string> features;  // xa, xb, xc, xd
  RandomWorld();
};

/// A random co-safe formula over the first `num_atoms` atoms with nesting
/// depth exactly `depth` along at least one path; temporal left operands of
/// U and T included.
fsa::Formula RandomFormula(std::mt19937_64& rng, const RandomWorld& world, int depth,
                           int num_atoms = 4);

/// A random trace of `steps` states over the world's features, values in
/// [-1, 1] away from 0 (so that atoms' robustness is never exactly 0).
fsa::Trace RandomTrace(std::mt19937_64& rng, const RandomWorld& world, int steps);

/// The letter (atom bitmask) of each state of a trace under the world's atoms.
std::vector<uint64_t> Letters(const fsa::Trace& trace, const std::vector<fsa::Formula>& atoms,
                              const std::vector<std::string>& features);

}  // namespace agrl::testing
