// Teleop holds the pose it stopped at: with the jog at zero the joints keep
// their angles (never a pull towards home), so the tip stays within 1 mm for
// 60 s, after a short move and after a long one, on every shipped robot;
// and the status line names the state as everywhere else, what D_q needs
// and how far the nearest such region is.

#include <gtest/gtest.h>

#include <string>

#include "app/live/teleop.h"
#include "app/task/task.h"
#include "fsa/automaton.h"
#include "sim/jog.h"
#include "tests/support/run.h"

namespace agrl::live {

using task::LoadTaskWorld;
using task::TaskWorld;

namespace {

struct Robot {
  const char* task;
  const char* env;
};

// Moves +x for `steps` control steps, stops, and returns the largest
// distance of the tip from where it was a quarter second after the stop,
// over the next 60 s.
double DriftAfterMove(TeleopSession* s, sim::TipJog* probe, const sim::World& world, int steps) {
  s->Key("w");
  for (int t = 0; t < steps; ++t) s->Tick();
  s->Key("space");
  const int hz = static_cast<int>(world.scene().control_hz);
  for (int t = 0; t < hz / 4; ++t) s->Tick();
  const Eigen::Vector3d at = probe->Tip(world);
  double worst = 0;
  for (int t = 0; t < 60 * hz; ++t) {
    s->Tick();
    worst = std::max(worst, (probe->Tip(world) - at).norm());
  }
  return worst;
}

TEST(TeleopHold, TheTipStaysWithinAMillimetreForAMinute) {
  for (const Robot& r :
       {Robot{"assets/tasks/task1.yaml", "arm"}, Robot{"assets/tasks/ur5_task1.yaml", "arm"},
        Robot{"assets/tasks/task1.yaml", "point"}}) {
    SCOPED_TRACE(std::string(r.task) + " " + r.env);
    TaskWorld tw = LoadTaskWorld(testing::Src(r.task), r.env, 100000);
    const fsa::Automaton a = fsa::Automaton::Build(tw.task.formula());
    KeyLogHeader header;
    header.max_steps = 100000;
    TeleopSession s(tw.task, *tw.world, a, sim::DemoFile(), header);
    sim::TipJog probe(*tw.world, 0.05, 4.0);
    const Eigen::Vector3d start = probe.Tip(*tw.world);
    // A short move, then a long one (the arm reaches out; before, it then
    // crept back towards home and flipped up).
    EXPECT_LT(DriftAfterMove(&s, &probe, *tw.world, 10), 1e-3);
    EXPECT_LT(DriftAfterMove(&s, &probe, *tw.world, 40), 1e-3);
    EXPECT_GT((probe.Tip(*tw.world) - start).x(), 0.05);  // it did move
    EXPECT_EQ(s.mode(), TeleopSession::Mode::kRecording);
  }
}

TEST(TeleopHold, TheStatusNamesTheStateWhatItNeedsAndHowFar) {
  TaskWorld tw = LoadTaskWorld(testing::Src("assets/tasks/task1.yaml"), "point", 100000);
  const fsa::Automaton a = fsa::Automaton::Build(tw.task.formula());
  TeleopSession s(tw.task, *tw.world, a, sim::DemoFile(), KeyLogHeader());
  const std::string needs = s.Needs(0);
  EXPECT_EQ(needs.rfind("q0 needs ", 0), 0u) << needs;
  EXPECT_NE(needs.find("red"), std::string::npos) << needs;
  EXPECT_NE(needs.find(" m away"), std::string::npos) << needs;
  for (const fsa::AutomatonState& st : a.states()) {
    if (st.accepting) {
      EXPECT_EQ(s.Needs(st.id), st.name + ": done");
    }
    if (st.trap) {
      EXPECT_NE(s.Needs(st.id).find("trap"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace agrl::live
