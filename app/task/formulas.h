#pragma once
// Formulas on the command line: `agrl fsa` and `agrl robustness` as
// functions. Each throws InputError (located diagnostics) for bad input.

#include <string>

#include "fsa/automaton.h"
#include "fsa/parse.h"

namespace agrl::task {

/// A formula as given: its text, an optional predicates file, the state limit.
struct FormulaInput {
  std::string formula;
  std::string predicates_path;
  fsa::PredicateTable predicates;
  fsa::ParseResult parsed;
  int max_states = fsa::Automaton::kDefaultMaxStates;
};

/// Draws an automaton into a PNG file. The renderer is media's: the front
/// binary, which links fsa alone, has none and hands `--png` to agrl-full.
using AutomatonPainter = void (*)(const fsa::Automaton& a, const std::string& png_path);

/// `agrl fsa`: the automaton as a table or JSON; DOT and PNG files on request
/// (a PNG needs `paint`).
void RunFsa(FormulaInput& in, bool json, const std::string& dot_path, const std::string& png_path,
            AutomatonPainter paint);

/// `agrl robustness`: the robustness of a CSV trace and the automaton's run.
void RunRobustness(FormulaInput& in, const std::string& trace_path, bool json, double rho_max);

}  // namespace agrl::task
