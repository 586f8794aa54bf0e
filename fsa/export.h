#pragma once
// The automaton as Graphviz DOT (for pictures) and JSON (for tools).

#include <string>

#include "fsa/automaton.h"

namespace agrl::fsa {

struct DotOptions {
  int highlight_state = -1;  ///< filled: the current automaton state
  int highlight_from = -1;   ///< with highlight_to: the edge just taken
  int highlight_to = -1;
  std::string font = "DejaVu Sans";
  bool left_to_right = true;
  /// Guards as edge labels (off: the layout leaves no room for them; a
  /// viewer shows them elsewhere).
  bool edge_labels = true;
};

/// qf is a double circle, the trap dashed and grey, guards label the edges,
/// an arrow from nowhere marks q0.
std::string ToDot(const Automaton& a, const DotOptions& options = {});

/// {"formula", "atoms", "states": [{id, name, initial, accepting, trap}],
///  "edges": [{from, to, guard}], "reward_guards": {name: guard},
///  "guards_minimal": bool}
std::string ToJson(const Automaton& a);

/// A JSON string literal (quotes included).
std::string JsonString(std::string_view s);

/// A JSON number; infinities are the strings "inf" / "-inf", NaN "nan".
std::string JsonNumber(double v);

}  // namespace agrl::fsa
