#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <limits>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "app/task/io.h"
#include "app/media_support.h"
#include "fsa/automaton.h"
#include "fsa/export.h"
#include "fsa/parse.h"
#include "fsa/robustness.h"

namespace agrl::app {
namespace {

struct FormulaInput {
  std::string formula;
  std::string predicates_path;
  fsa::PredicateTable predicates;
  fsa::ParseResult parsed;
  int max_states = fsa::Automaton::kDefaultMaxStates;
};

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
    out += Pad(a.states()[e.from].name, w) + Pad(a.states()[e.to].name, w) +
           a.GuardText(e.guard) + "\n";
  if (!a.guards_minimal())
    out += "\nnote: some guards have more than " + std::to_string(fsa::kExactSupport) +
           " atoms in their support; they are prime and irredundant but may not be minimum\n";
  return out;
}

void RunFsa(FormulaInput& in, bool json, const std::string& dot_path, const std::string& png_path) {
  if (!dot_path.empty()) CheckWritable(dot_path);
  if (!png_path.empty()) CheckWritable(png_path);
  ParseFormula(&in, /*free_atoms=*/true);
  fsa::Automaton a = fsa::Automaton::Build(in.parsed.formula, in.max_states);
  if (!dot_path.empty()) WriteFileAtomic(dot_path, fsa::ToDot(a));
  if (!png_path.empty()) WriteAutomatonPng(a, png_path);
  std::cout << (json ? fsa::ToJson(a) : Table(a));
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
  fsa::AtomEvaluator atoms(a.atoms(), trace.names());
  std::vector<uint64_t> letters(trace.num_steps());
  std::vector<double> row(trace.num_features()), atom_rho(a.atoms().size() + 1);
  for (int t = 0; t < trace.num_steps(); ++t) {
    for (int f = 0; f < trace.num_features(); ++f) row[f] = trace.at(t, f);
    atoms.Evaluate(row.data(), atom_rho.data(), &letters[t]);
  }
  std::vector<int> run = a.Run(letters);
  bool accepted = !run.empty() && run.back() == a.final_state();
  int first = a.FirstAccept(letters);

  if (json) {
    std::cout << "{\"robustness\": " << fsa::JsonNumber(rho)
              << ", \"satisfied\": " << (satisfied ? "true" : "false")
              << ", \"accepted\": " << (accepted ? "true" : "false") << ", \"steps_to_accept\": "
              << (first < 0 ? std::string("null") : std::to_string(first)) << "}\n";
    return;
  }
  std::cout << "formula          " << phi.ToString() << "\n"
            << "trace            " << trace_path << " (" << trace.num_steps() << " states)\n"
            << "robustness       " << fsa::JsonNumber(rho) << "\n"
            << "satisfied        " << (satisfied ? "yes" : "no") << "\n"
            << "automaton run    ";
  for (size_t t = 0; t < run.size() && t < 40; ++t)
    std::cout << (t ? " " : "") << a.states()[run[t]].name;
  if (run.size() > 40) std::cout << " ...";
  std::cout << "\naccepted         " << (accepted ? "yes" : "no") << "\n"
            << "steps to accept  " << (first < 0 ? std::string("never") : std::to_string(first))
            << "\n";
}

}  // namespace

void RegisterFsaCommands(CLI::App* app) {
  auto in = std::make_shared<FormulaInput>();
  auto json = std::make_shared<bool>(false);
  auto dot = std::make_shared<std::string>();
  CLI::App* fsa_cmd = app->add_subcommand(
      "fsa", "Build the minimal automaton of a task formula; print its states, guards and D_q");
  fsa_cmd->add_option("formula", in->formula, "scTLTL formula, e.g. 'F (red & F (green & F blue))'")
      ->required();
  fsa_cmd->add_option("--predicates", in->predicates_path,
                      "YAML file with predicates: {name: \"comparison\", ...}");
  fsa_cmd->add_flag("--json", *json, "print JSON instead of a table");
  fsa_cmd->add_option("--max-states", in->max_states, "stop when the construction finds more states (default 10000)")
      ->check(Count(1));
  fsa_cmd->add_option("--dot", *dot, "also write the automaton as Graphviz DOT to this file");
  auto png = std::make_shared<std::string>();
  fsa_cmd->add_option("--png", *png, "also draw the automaton into this PNG");
  fsa_cmd->callback([in, json, dot, png] { RunFsa(*in, *json, *dot, *png); });

  auto rin = std::make_shared<FormulaInput>();
  auto trace = std::make_shared<std::string>();
  auto rjson = std::make_shared<bool>(false);
  auto rho_max = std::make_shared<double>(std::numeric_limits<double>::infinity());
  CLI::App* rob = app->add_subcommand(
      "robustness", "Robustness, Boolean verdict and automaton run of a formula on a CSV trace");
  rob->add_option("formula", rin->formula, "scTLTL formula")->required();
  rob->add_option("--trace", *trace, "CSV: a header of feature names, one row per step")
      ->required();
  rob->add_option("--predicates", rin->predicates_path, "YAML predicates file");
  rob->add_flag("--json", *rjson, "print JSON");
  rob->add_option("--rho-max", *rho_max, "robustness of 'true' (default: infinity)")
      ->check([](const std::string& v) -> std::string {
        char* end = nullptr;
        double x = std::strtod(v.c_str(), &end);
        if (v.empty() || *end != '\0' || !(x > 0)) return "expected a positive number or inf, got '" + v + "'";
        return "";
      });
  rob->callback([rin, trace, rjson, rho_max] { RunRobustness(*rin, *trace, *rjson, *rho_max); });
}

}  // namespace agrl::app
