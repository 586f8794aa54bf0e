#include "app/task/formulas.h"

#include <cstdio>
#include <limits>
#include <stdexcept>

#include "app/task/io.h"
#include "base/report.h"
#include "fsa/automaton.h"
#include "fsa/export.h"
#include "fsa/parse.h"
#include "fsa/robustness.h"
#include "fsa/run.h"

namespace agrl::task {
namespace {

// Parses the formula (and the predicates file, if any); InputError with the
// located diagnostics on failure.
void ParseFormula(FormulaInput* in, bool free_atoms) {
  if (!in->predicates_path.empty()) LoadPredicates(in->predicates_path, &in->predicates);
  fsa::ParseOptions opts;
  opts.predicates = in->predicates_path.empty() ? nullptr : &in->predicates;
  opts.free_atoms = free_atoms && in->predicates_path.empty();
  in->parsed = fsa::Parse(in->formula, opts);
  if (!in->parsed.ok()) {
    fsa::Source src;
    src.text = in->formula;
    std::string text = fsa::FormatDiagnostics(src, in->parsed.errors);
    if (!text.empty() && text.back() == '\n') text.pop_back();
    throw InputError(text);
  }
}

std::string Pad(const std::string& s, size_t w) {
  return s.size() >= w ? s + " " : s + std::string(w - s.size(), ' ');
}

std::string Table(const fsa::Automaton& a) {
  std::string out;
  out += "formula  " + a.formula().ToString() + "\n";
  out += "atoms    ";
  for (size_t i = 0; i < a.atom_names().size(); ++i) out += (i ? ", " : "") + a.atom_names()[i];
  out += "\nstates   " + std::to_string(a.num_states()) + ":";
  for (const auto& s : a.states()) {
    out += " " + s.name;
    if (s.initial) out += " (initial)";
    if (s.accepting) out += " (final)";
    if (s.trap && !s.initial) out += " (trap)";
  }
  out += "\n\n";
  size_t w = 6;
  for (const auto& s : a.states()) w = std::max(w, s.name.size() + 2);
  out += Pad("state", w) + "D_q (reward guard)\n";
  for (const auto& s : a.states()) out += Pad(s.name, w) + a.GuardText(s.reward_guard) + "\n";
  out += "\n" + Pad("from", w) + Pad("to", w) + "guard\n";
  for (const auto& e : a.edges())
    out += Pad(a.states()[e.from].name, w) + Pad(a.states()[e.to].name, w) + a.GuardText(e.guard) +
           "\n";
  if (!a.guards_minimal())
    out += "\nnote: some guards have more than " + std::to_string(fsa::kExactSupport) +
           " atoms in their support; they are prime and irredundant but may not be minimum\n";
  return out;
}

}  // namespace

void RunFsa(FormulaInput& in, bool json, const std::string& dot_path, const std::string& png_path,
            AutomatonPainter paint) {
  if (!png_path.empty() && paint == nullptr)
    throw std::logic_error("RunFsa: a PNG was asked for without a painter");
  if (!dot_path.empty()) CheckWritable(dot_path);
  if (!png_path.empty()) CheckWritable(png_path);
  ParseFormula(&in, /*free_atoms=*/true);
  fsa::Automaton a = fsa::Automaton::Build(in.parsed.formula, in.max_states);
  if (!dot_path.empty()) WriteFileAtomic(dot_path, fsa::ToDot(a));
  if (!png_path.empty()) paint(a, png_path);
  base::Out() << (json ? fsa::ToJson(a) : Table(a));
}

void RunRobustness(FormulaInput& in, const std::string& trace_path, bool json, double rho_max) {
  ParseFormula(&in, /*free_atoms=*/false);
  fsa::Trace trace = LoadTraceCsv(trace_path);
  std::vector<fsa::Diagnostic> missing = fsa::CheckFeatures(in.parsed.features, trace.names());
  if (!missing.empty()) {
    fsa::Source src;
    src.text = in.formula;
    std::string text = fsa::FormatDiagnostics(src, missing);
    text.pop_back();
    throw InputError(text + "\n(the features are the header of " + trace_path + ")");
  }
  fsa::Formula phi = in.parsed.formula;
  fsa::RobustnessOptions ro;
  ro.rho_max = rho_max;
  fsa::RobustnessEvaluator eval(phi, trace.names(), ro);
  double rho = eval.Robustness(trace);
  bool satisfied = eval.Satisfied(trace);

  fsa::Automaton a = fsa::Automaton::Build(phi);
  const fsa::RunResult r = fsa::Run(a, trace);
  const std::vector<int>& run = r.q;
  const bool accepted = r.accepted;
  const int first = r.steps_to_accept;

  if (json) {
    base::Out() << "{\"robustness\": " << fsa::JsonNumber(rho)
                << ", \"satisfied\": " << (satisfied ? "true" : "false")
                << ", \"accepted\": " << (accepted ? "true" : "false") << ", \"steps_to_accept\": "
                << (first < 0 ? std::string("null") : std::to_string(first)) << "}\n";
    return;
  }
  base::Out() << "formula          " << phi.ToString() << "\n"
              << "trace            " << trace_path << " (" << trace.num_steps() << " states)\n"
              << "robustness       " << fsa::JsonNumber(rho) << "\n"
              << "satisfied        " << (satisfied ? "yes" : "no") << "\n"
              << "automaton run    ";
  for (size_t t = 0; t < run.size() && t < 40; ++t)
    base::Out() << (t ? " " : "") << a.states()[run[t]].name;
  if (run.size() > 40) base::Out() << " ...";
  base::Out() << "\naccepted         " << (accepted ? "yes" : "no") << "\n"
              << "steps to accept  " << (first < 0 ? std::string("never") : std::to_string(first))
              << "\n";
}

}  // namespace agrl::task
