#pragma once
// Task files: a formula, its predicates, the world it runs in.
//
//   env: arm              # or point
//   horizon: 100
//   epsilon: 0.05
//   formula: F (red & F (green & F blue))
//   predicates: {red: "dist_red < 0.05", ...}

#include <memory>
#include <string>

#include "fsa/automaton.h"
#include "fsa/parse.h"

namespace agrl::app {

struct Task {
  std::string path;
  std::string env = "arm";
  int horizon = 100;
  double epsilon = 0.05;
  std::string formula_text;
  /// The shaped-reward baseline: its regions and whether their order matters
  /// (r_phi1) or not (r_phi2). From `shaped: {regions: [...], ordered: B}`.
  std::vector<std::string> shaped_regions = {"red", "green", "blue"};
  bool shaped_ordered = true;
  std::unique_ptr<fsa::PredicateTable> predicates = std::make_unique<fsa::PredicateTable>();
  fsa::ParseResult parsed;
  fsa::Formula formula() const { return parsed.formula; }
};

/// Loads and checks a task file: YAML errors, formula and predicate errors,
/// unknown features (against `features`), each located in the file.
Task LoadTask(const std::string& path, const std::vector<std::string>& features);

/// Predicates as a JSON object {"name": "definition", ...}.
std::string PredicatesJson(const fsa::PredicateTable& table);

/// Parses a formula with the given predicates (InputError with carets).
fsa::ParseResult ParseWithPredicates(const std::string& text, const fsa::PredicateTable& preds,
                                     const std::string& source_name);

}  // namespace agrl::app
