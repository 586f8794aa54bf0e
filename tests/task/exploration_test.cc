// Exploration that moves the arm: the gripper's reach in an episode of the
// warm-up's noise alone, independent per step against Ornstein-Uhlenbeck
// noise of the same size (the no-demo presets' theta). Prints the figures
// docs/learning.md quotes.

#include <gtest/gtest.h>

#include <cstdio>

#include "app/task/task.h"
#include "app/task/worlds.h"
#include "learn/trainer.h"

namespace agrl::task {
namespace {

// The mean over episodes of the gripper's largest distance from where it
// started (from the observation's red - gripper vector, columns 7..9).
double MeanReach(double theta, double sigma) {
  std::unique_ptr<sim::World> world = MakeWorld("arm", 100);
  Task task = LoadTask(AGRL_TEST_SOURCE_DIR "/assets/tasks/task1.yaml", world->feature_names());
  fsa::Automaton a = fsa::Automaton::Build(task.formula());
  WorldEnv env(world.get());
  learn::ProductOptions o;
  o.failure_penalty = 0;  // unused here: nothing is learned
  auto mdp = learn::MakeProductMdp(env, a, o);
  learn::TrainConfig c;
  c.total_steps = c.warmup_steps = 3000;  // the noise process alone throughout
  c.eval_every = 1000000;
  c.eval_episodes = 1;
  c.warmup_noise = sigma;
  c.noise_theta = theta;
  c.curriculum = false;
  c.seed = 3;
  learn::Trainer trainer(*mdp, task.formula(), c, {});
  trainer.Run({});
  const learn::TrainerSnapshot s = trainer.Snapshot();
  const int j = world->action_size();  // red - gripper follows the joints
  double sum = 0, far = 0;
  int episodes = 0;
  Eigen::Vector3f start = s.obs.col(0).segment<3>(j);
  for (int i = 0; i < s.replay_size; ++i) {
    far = std::max(far, static_cast<double>((s.next_obs.col(i).segment<3>(j) - start).norm()));
    const bool last = i + 1 == s.replay_size || s.obs.col(i + 1) != s.next_obs.col(i);
    if (!last) continue;
    sum += far;
    ++episodes;
    far = 0;
    if (i + 1 < s.replay_size) start = s.obs.col(i + 1).segment<3>(j);
  }
  return sum / episodes;
}

TEST(Exploration, CorrelatedNoiseMovesTheArm) {
  const double white = MeanReach(1.0, 0.2), ou = MeanReach(0.15, 0.2), ou3 = MeanReach(0.15, 0.3);
  std::printf(
      "gripper reach in an episode (mean of the largest distance from the start): "
      "independent 0.2 rad/s %.3f m, OU theta 0.15 0.2 rad/s %.3f m, 0.3 rad/s %.3f m\n",
      white, ou, ou3);
  RecordProperty("reach_white", std::to_string(white));
  RecordProperty("reach_ou", std::to_string(ou));
  EXPECT_GT(ou, 2 * white);
  EXPECT_GT(ou3, ou);
}

}  // namespace
}  // namespace agrl::task
