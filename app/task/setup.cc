#include "app/task/setup.h"

#include <yaml-cpp/yaml.h>

#include "app/task/io.h"
#include "app/task/task.h"
#include "base/printable.h"
#include "base/report.h"

namespace agrl::task {

namespace {

// The run's recorded formula and predicates in place of the task file's,
// when the file has changed since (a note on stderr says what differs).
void UseRecordedTask(Task* task, const SetupOptions& o) {
  const std::string now_formula = task->formula().ToString();
  const std::string now_predicates = PredicatesJson(*task->predicates);
  if (now_formula == o.formula &&
      (o.predicates_json.empty() || now_predicates == o.predicates_json))
    return;
  auto table = std::make_unique<fsa::PredicateTable>();
  if (!o.predicates_json.empty()) {
    YAML::Node defs;
    try {
      defs = YAML::Load(o.predicates_json);
    } catch (const YAML::Exception& e) {
      throw InputError(base::Printable(o.recorded_in) +
                       ": error: its predicates are not readable (" + e.msg + ")");
    }
    if (!defs.IsMap())
      throw InputError(base::Printable(o.recorded_in) +
                       ": error: its predicates are not a mapping of names to definitions");
    for (const auto& kv : defs) {
      const std::string name = kv.first.Scalar();
      std::vector<fsa::Diagnostic> d = table->Define(
          name,
          fsa::Source{o.recorded_in + " (recorded predicate " + name + ")", kv.second.Scalar()});
      if (!d.empty()) throw InputError(fsa::FormatDiagnostics(fsa::Source{}, d));
    }
  }
  fsa::ParseResult parsed = ParseWithPredicates(o.formula, *table, o.recorded_in + " (formula)");
  base::Note() << "note: " << base::Printable(task->path) << " has changed since the run was made ("
               << (now_formula != o.formula ? "its formula" : "its predicates")
               << " now differ); using the run's own, recorded in "
               << base::Printable(o.recorded_in) << "\n";
  task->predicates = std::move(table);
  task->parsed = std::move(parsed);
  task->formula_text = o.formula;
}

}  // namespace

std::unique_ptr<TaskSetup> MakeTaskSetup(const std::string& task_path, const SetupOptions& o) {
  if (o.reward != "fsa" && !IsShaped(o.reward))
    throw InputError("error: reward '" + o.reward + "': expected fsa, shaped or shaped-plus");
  auto s = std::make_unique<TaskSetup>();
  TaskWorld tw = LoadTaskWorld(task_path, o.env, o.horizon);
  s->task = std::move(tw.task);
  s->world = std::move(tw.world);
  if (o.scene != nullptr) {
    // The world the run was trained in, whatever the task file says now.
    s->task.scene = *o.scene;
    s->task.scene.horizon = s->task.horizon;
    s->world = WorldOf(s->task.scene);
    CheckTaskFeatures(s->task, s->world->feature_names());
  }
  if (!o.formula.empty()) UseRecordedTask(&s->task, o);
  s->env_name = s->task.env;
  s->env = std::make_unique<WorldEnv>(s->world.get());
  s->automaton = std::make_unique<fsa::Automaton>(fsa::Automaton::Build(s->task.formula()));
  s->reward = o.reward;
  s->product = o.product;
  s->mdp = MakeMdp(*s, o.product.gamma);
  return s;
}

bool IsShaped(const std::string& reward) { return reward == "shaped" || reward == "shaped-plus"; }

learn::ShapedOptions ShapedOptionsOf(const TaskSetup& s, double shaped_gamma) {
  learn::ShapedOptions o;
  o.regions = s.task.shaped_regions;
  o.ordered = s.task.shaped_ordered;
  o.epsilon = s.task.epsilon;
  o.gamma = shaped_gamma;
  o.termination_penalty = s.product.failure_penalty;
  if (s.reward == "shaped-plus") {
    o.observe_progress = true;
    o.success_bonus = s.product.success_bonus;
    o.progress_bonus = s.product.progress_bonus;
  }
  return o;
}

std::unique_ptr<learn::Mdp> MakeMdp(const TaskSetup& s, double shaped_gamma) {
  if (IsShaped(s.reward))
    return learn::MakeShapedMdp(*s.env, *s.automaton, ShapedOptionsOf(s, shaped_gamma));
  return learn::MakeProductMdp(*s.env, *s.automaton, s.product);
}

}  // namespace agrl::task
