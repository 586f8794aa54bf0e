#include "app/task/setup.h"

#include "app/task/io.h"

namespace agrl::app {

std::unique_ptr<TaskSetup> MakeTaskSetup(const std::string& task_path, const SetupOptions& o) {
  if (o.reward != "fsa" && o.reward != "shaped")
    throw InputError("error: reward '" + o.reward + "': expected fsa or shaped");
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
  s->env_name = s->task.env;
  s->env = std::make_unique<WorldEnv>(s->world.get());
  s->automaton = std::make_unique<fsa::Automaton>(fsa::Automaton::Build(s->task.formula()));
  s->reward = o.reward;
  s->product = o.product;
  s->mdp = MakeMdp(*s, o.product.gamma);
  return s;
}

std::unique_ptr<learn::Mdp> MakeMdp(const TaskSetup& s, double shaped_gamma) {
  if (s.reward == "shaped")
    return learn::MakeShapedMdp(*s.env, *s.automaton, s.task.shaped_regions, s.task.shaped_ordered,
                                s.task.epsilon, shaped_gamma, s.product.failure_penalty);
  return learn::MakeProductMdp(*s.env, *s.automaton, s.product);
}

}  // namespace agrl::app
