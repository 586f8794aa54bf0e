// A stand-in for a person at `agrl teleop`: it watches the gripper and the
// disk the task's automaton waits for, and presses one jog key at a time
// as a person would (up, over along x, then y, down into the disk, up
// again), Enter when the task is done. It writes what it pressed as a key
// log; `agrl teleop --keys LOG` turns the log into demonstrations. This is
// how examples/teleop/*.keys were made.
//
//   teleop_person --task assets/tasks/task1.yaml --n 10 --seed 0 --out task1_arm.keys

#include <Eigen/Core>
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>

#include "app/live/teleop.h"
#include "app/task/chooser.h"
#include "app/task/demos.h"
#include "app/task/io.h"
#include "app/task/task.h"
#include "app/task/worlds.h"

namespace {

using agrl::live::TeleopSession;

struct Person {
  double travel = 0.12;             // m: the height it moves at between disks
  double hover = 0.02;              // m above a disk's centre
  double tolerance = 0.012;         // m: close enough along an axis
  int reaction = 2;                 // control steps between looking and pressing
  double fast = 0.39, slow = 0.16;  // m/s: 0.2 after three + presses, after one -
};

int Run(int argc, char** argv) {
  std::string task_path, out, env;
  int n = 10;
  uint64_t seed = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    std::string k = argv[i], v = argv[i + 1];
    if (k == "--task")
      task_path = v;
    else if (k == "--out")
      out = v;
    else if (k == "--env")
      env = v;
    else if (k == "--n")
      n = std::stoi(v);
    else if (k == "--seed")
      seed = std::stoull(v);
    else {
      std::cerr << "teleop_person: unknown option " << k << "\n";
      return 2;
    }
  }
  if (task_path.empty() || out.empty()) {
    std::cerr << "usage: teleop_person --task T --out LOG [--n 10] [--seed 0] [--env E]\n";
    return 2;
  }
  agrl::task::TaskWorld tw = agrl::task::LoadTaskWorld(task_path, env, 100000);
  agrl::fsa::Automaton a = agrl::fsa::Automaton::Build(tw.task.formula());
  agrl::live::KeyLogHeader header;
  header.seed = seed;
  TeleopSession s(tw.task, *tw.world, a, agrl::task::NewDemoFile(tw.task, *tw.world), header);
  agrl::task::AutomatonChooser chooser(a, tw.world->scene(), tw.world->feature_names(),
                                       agrl::task::DiskOrder::kFixed);
  std::mt19937_64 rng(seed);
  std::ofstream log(out);
  log << "# agrl teleop key log: one line per key press, 'STEP KEY' (the control step it came "
         "before)\n# made by teleop_person (tests/live/teleop_person.cc), standing in for a "
         "person\n# task "
      << task_path << "\n# seed " << header.seed << "\n# max-steps " << header.max_steps
      << "\n# jog " << header.jog << "\n";
  Person p;
  std::vector<double> f(tw.world->feature_names().size());
  std::string held;
  int scene = -1, since = 0, kept = 0;
  long step = 0;
  auto press = [&](const std::string& key) {
    log << step << " " << key << "\n";
    s.Key(key);
    since = 0;
  };
  for (; kept < n && step < 200000; ++step) {
    const agrl::sim::World& w = s.world();
    if (s.scene_index() != scene) {  // a new scene: look at it
      scene = s.scene_index();
      w.Features(f.data());
      chooser.Reset(f.data());
      held.clear();
    }
    ++since;
    if (since >= p.reaction) {
      int target = chooser.Choose(rng);
      std::string want;
      if (s.mode() != TeleopSession::Mode::kWaiting && target < 0) {
        press("enter");  // done: keep it
        kept = s.kept_this_session();
      } else if (s.mode() == TeleopSession::Mode::kStopped) {
        press("backspace");  // it went wrong: try the scene again
      } else {
        Eigen::Vector3d g = w.gripper(), goal = w.region(target) + Eigen::Vector3d(0, 0, p.hover);
        Eigen::Vector3d e = goal - g;
        // Over the disk: within the tolerance, or twice that while already
        // going down (a person does not correct every wobble).
        const double tol = held == "f" ? 2 * p.tolerance : p.tolerance;
        const bool over = std::abs(e.x()) < tol && std::abs(e.y()) < tol;
        double along = 0;  // how far to go along the axis it moves on
        if (!over && g.z() < p.travel - 0.02)
          want = "r", along = p.travel - g.z();
        else if (!over && std::abs(e.x()) >= tol)
          want = e.x() > 0 ? "w" : "s", along = std::abs(e.x());
        else if (!over)
          want = e.y() > 0 ? "a" : "d", along = std::abs(e.y());
        else if (g.z() > goal.z() + 0.005)
          want = "f", along = g.z() - goal.z();
        else
          want = "space";
        // Fast when far, slow when close: one +/- press per look.
        const double wanted = along > 0.08 ? p.fast : p.slow;
        if (s.jog_speed() < wanted / 1.1)
          press("plus");
        else if (s.jog_speed() > wanted * 1.1)
          press("minus");
        if (want != held) {
          press(want);
          held = want;
        }
      }
    }
    if (kept >= n) break;
    s.Tick();
    if (s.mode() == TeleopSession::Mode::kRecording) {
      w.Features(f.data());
      chooser.Observe(f.data());
    }
  }
  press("q");
  log << "# end\n";
  std::cerr << "teleop_person: " << kept << " demonstrations in " << step << " steps to " << out
            << "\n";
  return kept == n ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
