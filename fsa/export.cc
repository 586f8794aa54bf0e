#include "fsa/export.h"

#include <charconv>
#include <cmath>

namespace agrl::fsa {

std::string JsonString(std::string_view s) {
  std::string out = "\"";
  for (char ch : s) {
    auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string JsonNumber(double v) {
  if (std::isnan(v)) return "\"nan\"";
  if (std::isinf(v)) return v > 0 ? "\"inf\"" : "\"-inf\"";
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

namespace {

std::string DotQuote(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string ToDot(const Automaton& a, const DotOptions& o) {
  std::string out = "digraph automaton {\n";
  if (o.left_to_right) out += "  rankdir=LR;\n";
  out += "  node [shape=circle, fontname=" + DotQuote(o.font) + "];\n";
  out += "  edge [fontname=" + DotQuote(o.font) + "];\n";
  out += "  __start [shape=point, label=\"\", width=0.08];\n";
  for (const AutomatonState& s : a.states()) {
    std::string attrs = "label=" + DotQuote(s.name);
    if (s.accepting) attrs += ", shape=doublecircle";
    if (s.trap) attrs += ", style=dashed, color=gray40, fontcolor=gray40";
    if (s.id == o.highlight_state) {
      attrs += s.trap ? ", style=\"filled,dashed\"" : ", style=filled";
      attrs += ", fillcolor=\"#f6c945\"";
    }
    out += "  " + s.name + " [" + attrs + "];\n";
  }
  out += "  __start -> " + a.states()[a.initial()].name + ";\n";
  for (const AutomatonEdge& e : a.edges()) {
    std::string attrs = o.edge_labels ? "label=" + DotQuote(a.GuardText(e.guard))
                                      : "tooltip=" + DotQuote(a.GuardText(e.guard));
    if (e.from == o.highlight_from && e.to == o.highlight_to)
      attrs += ", color=\"#d62728\", fontcolor=\"#d62728\", penwidth=2.5";
    out += "  " + a.states()[e.from].name + " -> " + a.states()[e.to].name + " [" + attrs + "];\n";
  }
  out += "}\n";
  return out;
}

std::string ToJson(const Automaton& a) {
  std::string out = "{\n  \"formula\": " + JsonString(a.formula().ToString()) + ",\n  \"atoms\": [";
  for (size_t i = 0; i < a.atom_names().size(); ++i)
    out += (i ? ", " : "") + JsonString(a.atom_names()[i]);
  out += "],\n  \"states\": [\n";
  for (size_t i = 0; i < a.states().size(); ++i) {
    const AutomatonState& s = a.states()[i];
    out += "    {\"id\": " + std::to_string(s.id) + ", \"name\": " + JsonString(s.name) +
           ", \"initial\": " + (s.initial ? "true" : "false") +
           ", \"accepting\": " + (s.accepting ? "true" : "false") +
           ", \"trap\": " + (s.trap ? "true" : "false") + "}" +
           (i + 1 < a.states().size() ? ",\n" : "\n");
  }
  out += "  ],\n  \"edges\": [\n";
  for (size_t i = 0; i < a.edges().size(); ++i) {
    const AutomatonEdge& e = a.edges()[i];
    out += "    {\"from\": " + std::to_string(e.from) + ", \"to\": " + std::to_string(e.to) +
           ", \"guard\": " + JsonString(a.GuardText(e.guard)) + "}" +
           (i + 1 < a.edges().size() ? ",\n" : "\n");
  }
  out += "  ],\n  \"reward_guards\": {";
  for (size_t i = 0; i < a.states().size(); ++i) {
    const AutomatonState& s = a.states()[i];
    out += (i ? ", " : "") + JsonString(s.name) + ": " + JsonString(a.GuardText(s.reward_guard));
  }
  out += "},\n  \"guards_minimal\": ";
  out += a.guards_minimal() ? "true" : "false";
  out += "\n}\n";
  return out;
}

}  // namespace agrl::fsa
