// A user's program against the installed agrl: parse a formula, build its
// automaton, step a world with a proportional controller toward the red
// disk and run the automaton on the atoms' letters until it accepts.

#include <Eigen/Core>
#include <cstdio>
#include <memory>
#include <vector>

#include "fsa/automaton.h"
#include "fsa/parse.h"
#include "fsa/robustness.h"
#include "sim/scene.h"
#include "sim/world.h"

int main() {
  agrl::fsa::ParseResult parsed = agrl::fsa::Parse("F (dist_red < 0.05 & F dist_green < 0.05)");
  if (!parsed.ok()) {
    std::fprintf(stderr, "parse failed: %s\n", parsed.errors[0].message.c_str());
    return 1;
  }
  agrl::fsa::Automaton automaton = agrl::fsa::Automaton::Build(parsed.formula);
  std::unique_ptr<agrl::sim::World> world =
      agrl::sim::MakeWorld(agrl::sim::PaperScene(agrl::sim::RobotSpec::Type::kPoint));
  agrl::fsa::AtomEvaluator atoms(automaton.atoms(), world->feature_names());
  world->Reset(7);
  std::vector<double> features(world->feature_names().size()), rho(atoms.num_atoms());
  std::vector<double> action(static_cast<size_t>(world->action_size()));
  int q = automaton.initial(), steps = 0;
  for (; steps < world->horizon() && q != automaton.final_state(); ++steps) {
    // Toward red until q0 is left, then toward green.
    const Eigen::Vector3d goal = world->region(q == automaton.initial() ? 0 : 1);
    const Eigen::Vector3d v = 8.0 * (goal - world->gripper());
    for (int i = 0; i < 3; ++i) action[static_cast<size_t>(i)] = v[i];
    world->Step(action.data());
    world->Features(features.data());
    uint64_t letter = 0;
    atoms.Evaluate(features.data(), rho.data(), &letter);
    q = automaton.Step(q, letter);
  }
  std::printf("automaton: %d states; q = %d after %d steps (%s)\n", automaton.num_states(), q,
              steps, q == automaton.final_state() ? "accepted" : "not accepted");
  return q == automaton.final_state() ? 0 : 1;
}
