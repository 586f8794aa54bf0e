// agrl fsa and agrl robustness: their options; the work is agrl::task's
// (app/task/formulas.h).

#include <CLI/CLI.hpp>
#include <memory>

#include "app/cli_checks.h"
#include "app/command_table.h"
#include "app/commands.h"
#include "app/task/formulas.h"

namespace agrl::app {

using task::AutomatonPainter;

using task::FormulaInput;
using task::RunFsa;
using task::RunRobustness;

void RegisterFsaCommands(CLI::App* app, AutomatonPainter paint) {
  auto in = std::make_shared<FormulaInput>();
  auto json = std::make_shared<bool>(false);
  auto dot = std::make_shared<std::string>();
  CLI::App* fsa_cmd = app->add_subcommand("fsa", Describe("fsa"));
  fsa_cmd->add_option("formula", in->formula, "scTLTL formula, e.g. 'F (red & F (green & F blue))'")
      ->required();
  fsa_cmd->add_option("--predicates", in->predicates_path,
                      "YAML file with predicates: {name: \"comparison\", ...}");
  fsa_cmd->add_flag("--json", *json, "print JSON instead of a table");
  fsa_cmd
      ->add_option("--max-states", in->max_states,
                   "stop when the construction finds more states (default 10000)")
      ->check(Count(1, 1000000));
  fsa_cmd->add_option("--dot", *dot, "also write the automaton as Graphviz DOT to this file");
  auto png = std::make_shared<std::string>();
  fsa_cmd->add_option("--png", *png, "also draw the automaton into this PNG");
  fsa_cmd->callback([in, json, dot, png, paint] { RunFsa(*in, *json, *dot, *png, paint); });

  auto rin = std::make_shared<FormulaInput>();
  auto trace = std::make_shared<std::string>();
  auto rjson = std::make_shared<bool>(false);
  auto rho_max = std::make_shared<double>(std::numeric_limits<double>::infinity());
  CLI::App* rob = app->add_subcommand("robustness", Describe("robustness"));
  rob->add_option("formula", rin->formula, "scTLTL formula")->required();
  rob->add_option("--trace", *trace, "CSV: a header of feature names, one row per step")
      ->required();
  rob->add_option("--predicates", rin->predicates_path, "YAML predicates file");
  rob->add_flag("--json", *rjson, "print JSON");
  rob->add_option("--rho-max", *rho_max, "robustness of 'true' (default: infinity)")
      ->check([](const std::string& v) -> std::string {
        char* end = nullptr;
        double x = std::strtod(v.c_str(), &end);
        if (v.empty() || *end != '\0' || !(x > 0))
          return "expected a positive number or inf, got '" + v + "'";
        return "";
      });
  rob->callback([rin, trace, rjson, rho_max] { RunRobustness(*rin, *trace, *rjson, *rho_max); });
}

}  // namespace agrl::app
