// Hindsight relabelling of region positions (sim/relabel.h, through
// task::WorldEnv): over random scenes, episodes and formulas, the moved
// centres keep the scene's rules (obstacles and fixed regions untouched,
// each moved region inside its sample box, at its height, under the
// gripper at a later step than the one before it, the separation rule
// kept), and a relabelled state's observation, features, letter, q' and
// reward are those the world itself computes with its regions there.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "app/task/task.h"
#include "app/task/worlds.h"
#include "fsa/automaton.h"
#include "fsa/robustness.h"
#include "learn/mdp.h"
#include "learn/trainer.h"
#include "tests/support/learn_fixtures.h"

namespace agrl::task {
namespace {

struct Case {
  const char* task;
  const char* env;  // "" : the task's own world
};

// Formulas over the scene's regions, picked at random: sequences, any
// order, avoidance; each parsed over the world's features.
std::string RandomFormula(const sim::SceneSpec& scene, std::mt19937_64& rng) {
  std::vector<std::string> targets, obstacles;
  for (const sim::RegionSpec& r : scene.regions)
    (r.role == sim::RegionRole::kTarget ? targets : obstacles).push_back(r.name);
  std::shuffle(targets.begin(), targets.end(), rng);
  const std::string a = targets[0], b = targets.size() > 1 ? targets[1] : targets[0];
  const std::string c = targets.size() > 2 ? targets[2] : b;
  const std::string avoid = obstacles.empty() ? c : obstacles[0];
  const std::string forms[] = {"F (" + a + " & F (" + b + " & F " + c + "))",
                               "F " + a + " & F " + b + " & F " + c, "!" + b + " U " + a,
                               "!" + avoid + " U (" + a + " & (!" + avoid + " U " + b + "))",
                               "F (" + a + " & X F " + b + ")"};
  return forms[std::uniform_int_distribution<int>(0, 4)(rng)];
}

TEST(Relabel, MovedRegionsKeepTheScenesRulesAndReadAsTheWorldDoes) {
  const Case cases[] = {{"task1.yaml", "arm"},   {"task2.yaml", "point"}, {"avoid_hazard.yaml", ""},
                        {"point_five.yaml", ""}, {"four_disks.yaml", ""}, {"desk5_task1.yaml", ""}};
  int moved_total = 0, checked_states = 0;
  for (const Case& k : cases) {
    SCOPED_TRACE(k.task);
    TaskWorld tw =
        LoadTaskWorld(std::string(AGRL_TEST_SOURCE_DIR "/assets/tasks/") + k.task, k.env);
    sim::World& w = *tw.world;
    WorldEnv env(&w);
    const learn::RegionRelabeller& rl = *env.relabeller();
    const sim::SceneSpec& scene = w.scene();
    const int n = w.num_regions(), size = rl.state_size();
    for (uint64_t seed = 0; seed < 12; ++seed) {
      SCOPED_TRACE(seed);
      std::mt19937_64 rng(seed * 7 + 1);
      // A formula of the task's own, or a random one over its regions.
      const std::string text = seed % 3 == 0 ? tw.task.formula_text : RandomFormula(scene, rng);
      fsa::ParseResult parsed = ParseWithPredicates(text, *tw.task.predicates, "test formula");
      ASSERT_TRUE(parsed.ok()) << text;
      const fsa::Automaton a = fsa::Automaton::Build(parsed.formula);
      fsa::AtomEvaluator atoms(a.atoms(), w.feature_names());
      learn::ProductOptions o;
      o.progress_bonus = 2;

      // An episode of a random policy, with each state recorded.
      env.Reset(1000 + seed);
      std::vector<double> states(static_cast<size_t>(size) * (w.horizon() + 1));
      std::vector<std::vector<double>> saved;
      int count = 0;
      std::uniform_real_distribution<double> u(-w.action_limit(), w.action_limit());
      std::vector<double> action(static_cast<size_t>(w.action_size()));
      for (int t = 0;; ++t) {
        rl.RecordState(states.data() + static_cast<size_t>(t) * size);
        saved.push_back(w.SaveState());
        count = t + 1;
        if (t == 60) break;
        for (double& x : action) x = u(rng);
        if (env.Step(action.data()).terminated) break;
      }
      std::vector<double> centres(static_cast<size_t>(3 * n)), moved(centres.size());
      rl.Centres(centres.data());
      const int how_many = rl.Propose(states.data(), count, centres.data(), rng, moved.data());
      moved_total += how_many;

      // The rules of the scene.
      int changed = 0, last_step = 0;
      for (int i = 0; i < n; ++i) {
        const sim::RegionSpec& r = scene.regions[static_cast<size_t>(i)];
        const Eigen::Vector3d from(centres[3 * i], centres[3 * i + 1], centres[3 * i + 2]);
        const Eigen::Vector3d to(moved[3 * i], moved[3 * i + 1], moved[3 * i + 2]);
        if (r.role == sim::RegionRole::kObstacle || !r.sampled) {
          EXPECT_EQ(from, to) << r.name << " is an obstacle or fixed: it never moves";
          continue;
        }
        if (from == to) continue;
        ++changed;
        EXPECT_EQ(to.z(), from.z()) << r.name;
        EXPECT_GE(to.x(), r.sample_lo.x()) << r.name;
        EXPECT_LE(to.x(), r.sample_hi.x()) << r.name;
        EXPECT_GE(to.y(), r.sample_lo.y()) << r.name;
        EXPECT_LE(to.y(), r.sample_hi.y()) << r.name;
        int at = -1;  // the step whose gripper it sits under, after the previous region's
        for (int t = last_step + 1; t < count && at < 0; ++t) {
          const double* g = states.data() + static_cast<size_t>(t) * size + w.observation_size();
          if (g[0] == to.x() && g[1] == to.y()) at = t;
        }
        EXPECT_GT(at, last_step) << r.name << ": not under the gripper after step " << last_step;
        if (at > 0) last_step = at;
      }
      EXPECT_EQ(changed, how_many);
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
          const Eigen::Vector3d ci(moved[3 * i], moved[3 * i + 1], moved[3 * i + 2]);
          const Eigen::Vector3d cj(moved[3 * j], moved[3 * j + 1], moved[3 * j + 2]);
          const double need = std::max(scene.min_separation,
                                       scene.regions[static_cast<size_t>(i)].BoundingRadius() +
                                           scene.regions[static_cast<size_t>(j)].BoundingRadius());
          EXPECT_GE((ci - cj).norm(), need) << i << ", " << j;
        }

      // Each state relabelled against the world put in it with the moved
      // regions: the same observation, features, letter, q' and reward.
      std::vector<double> obs(static_cast<size_t>(w.observation_size())),
          feats(w.feature_names().size()), world_obs(obs.size()), world_feats(feats.size());
      std::vector<double> rho(atoms.num_atoms() + 1), world_rho(rho.size());
      for (int t = 0; t < count; ++t) {
        rl.Relabel(states.data() + static_cast<size_t>(t) * size, moved.data(), obs.data(),
                   feats.data());
        std::vector<double> s = saved[static_cast<size_t>(t)];
        const size_t first_centre = s.size() - 1 - 3 * static_cast<size_t>(n);
        for (size_t m = 0; m < moved.size(); ++m) s[first_centre + m] = moved[m];
        w.RestoreState(s);
        w.Observe(world_obs.data());
        w.Features(world_feats.data());
        ASSERT_EQ(obs, world_obs) << "step " << t;
        ASSERT_EQ(feats, world_feats) << "step " << t;
        uint64_t letter = 0, world_letter = 0;
        atoms.Evaluate(feats.data(), rho.data(), &letter);
        atoms.Evaluate(world_feats.data(), world_rho.data(), &world_letter);
        EXPECT_EQ(letter, world_letter);
        for (const fsa::AutomatonState& q : a.states()) {
          const learn::ProductOutcome mine =
              learn::ProductTransition(a, o, q.id, letter, rho.data(), false);
          const learn::ProductOutcome theirs =
              learn::ProductTransition(a, o, q.id, world_letter, world_rho.data(), false);
          EXPECT_EQ(mine.next, theirs.next);
          EXPECT_EQ(mine.reward, theirs.reward);
        }
        ++checked_states;
      }
      // With the episode's own centres a state reads as it did.
      w.RestoreState(saved[0]);
      rl.Relabel(states.data(), centres.data(), obs.data(), feats.data());
      w.Observe(world_obs.data());
      w.Features(world_feats.data());
      EXPECT_EQ(obs, world_obs);
      EXPECT_EQ(feats, world_feats);
    }
  }
  // The property was exercised: regions did move, states were compared.
  EXPECT_GT(moved_total, 20);
  EXPECT_GT(checked_states, 1000);
}

// An Env that owns its world (the resume fixture builds three).
class OwnedWorldEnv final : public learn::Env {
 public:
  explicit OwnedWorldEnv(std::unique_ptr<sim::World> w)
      : world_(std::move(w)), env_(world_.get()) {}
  int observation_size() const override { return env_.observation_size(); }
  int action_size() const override { return env_.action_size(); }
  double action_limit() const override { return env_.action_limit(); }
  const std::vector<std::string>& feature_names() const override { return env_.feature_names(); }
  int horizon() const override { return env_.horizon(); }
  void Reset(uint64_t seed) override { env_.Reset(seed); }
  learn::EnvStep Step(const double* a) override { return env_.Step(a); }
  void Observe(double* o) const override { env_.Observe(o); }
  void Features(double* f) const override { env_.Features(f); }
  const learn::RegionRelabeller* relabeller() const override { return env_.relabeller(); }

 private:
  std::unique_ptr<sim::World> world_;
  WorldEnv env_;
};

// Training with relabelling stores the relabelled episodes as well, and
// resumes bit for bit (its draws come from the trainer's checkpointed
// generator); without counterfactual experience it does nothing.
TEST(Relabel, TrainingStoresRelabelledEpisodesAndResumesBitForBit) {
  TaskWorld tw = LoadTaskWorld(AGRL_TEST_SOURCE_DIR "/assets/tasks/task1.yaml", "point");
  const fsa::Automaton a = fsa::Automaton::Build(tw.task.formula());
  learn::TrainConfig c = learn::Preset("fast");
  c.total_steps = 4000;
  c.eval_every = 2000;
  c.eval_episodes = 2;
  c.warmup_steps = 500;
  c.crm = true;
  c.relabel = 1;
  c.seed = 2;
  WorldEnv env(tw.world.get());
  auto mdp = learn::MakeProductMdp(env, a);
  learn::Trainer trainer(*mdp, tw.task.formula(), c, {});
  trainer.Run({});
  EXPECT_GT(trainer.relabelled_episodes(), 10);
  const learn::TrainerSnapshot s = trainer.Snapshot();
  EXPECT_TRUE(s.crm);
  EXPECT_GT(s.replay_size, trainer.env_steps());  // the relabelled rows besides the real ones

  // Two copies per episode: more relabelled episodes than episodes.
  learn::TrainConfig twice = c;
  twice.relabel = 2;
  WorldEnv env3(tw.world.get());
  auto mdp3 = learn::MakeProductMdp(env3, a);
  learn::Trainer two(*mdp3, tw.task.formula(), twice, {});
  two.Run({});
  EXPECT_GT(two.relabelled_episodes(), two.episodes());
  EXPECT_LE(two.relabelled_episodes(), 2 * two.episodes());
  EXPECT_LE(trainer.relabelled_episodes(), trainer.episodes());

  learn::TrainConfig plain = c;
  plain.crm = false;
  WorldEnv env2(tw.world.get());
  auto mdp2 = learn::MakeProductMdp(env2, a);
  learn::Trainer without(*mdp2, tw.task.formula(), plain, {});
  without.Run({});
  EXPECT_EQ(without.relabelled_episodes(), 0);

  const std::string path = ::testing::TempDir() + "/relabel_resume.h5";
  learn::test::ExpectResumeIsBitExact(
      tw.task.formula(), a, c,
      [] {
        return std::make_unique<OwnedWorldEnv>(
            LoadTaskWorld(AGRL_TEST_SOURCE_DIR "/assets/tasks/task1.yaml", "point").world);
      },
      2500, path);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace agrl::task
