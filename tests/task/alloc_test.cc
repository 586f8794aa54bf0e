// learn: the training loop's hot path does not allocate. This binary
// replaces malloc and friends (forwarding to glibc's) with counting
// versions, so it sees Eigen's, the standard library's and operator new's
// allocations alike. A training cycle (exploration episodes, then the
// updates: replay sampling, DDPG or TD3, priority updates) that runs no
// evaluation must allocate nothing once the first cycles have sized the
// buffers: on a 1-D test env and on the arm (Bullet). Not under the
// sanitizers, which own malloc themselves.

#include <gtest/gtest.h>
#include <link.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "app/task/task.h"
#include "app/task/worlds.h"
#include "learn/trainer.h"
#include "tests/support/learn_fixtures.h"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define AGRL_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer)
#define AGRL_COUNT_ALLOCATIONS 0
#endif
#endif
#if !defined(AGRL_COUNT_ALLOCATIONS) && defined(__GLIBC__)
#define AGRL_COUNT_ALLOCATIONS 1
#endif
#if !defined(AGRL_COUNT_ALLOCATIONS)
#define AGRL_COUNT_ALLOCATIONS 0
#endif

namespace {
std::atomic<long long> g_allocations{0};
// Bullet's collision pipeline allocates through its own allocator (in
// libLinearMath) when contact pairs appear and in the compound-shape
// narrowphase; those are counted apart, by the caller's address.
std::atomic<long long> g_bullet_allocations{0};
uintptr_t g_bullet_begin = 0, g_bullet_end = 0;

// The address range of Bullet's libLinearMath (its allocator's code).
void FindBulletAllocator() {
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void*) {
        if (info->dlpi_name == nullptr || std::strstr(info->dlpi_name, "libLinearMath") == nullptr)
          return 0;
        for (int i = 0; i < info->dlpi_phnum; ++i) {
          const auto& ph = info->dlpi_phdr[i];
          if (ph.p_type != PT_LOAD || !(ph.p_flags & PF_X)) continue;
          g_bullet_begin = info->dlpi_addr + ph.p_vaddr;
          g_bullet_end = g_bullet_begin + ph.p_memsz;
        }
        return 1;
      },
      nullptr);
}
}  // namespace

#if AGRL_COUNT_ALLOCATIONS
namespace {
void Count(const void* caller) {
  auto a = reinterpret_cast<uintptr_t>(caller);
  if (a >= g_bullet_begin && a < g_bullet_end)
    g_bullet_allocations.fetch_add(1, std::memory_order_relaxed);
  else
    g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void __libc_free(void*);

void* malloc(size_t n) {
  Count(__builtin_return_address(0));
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t size) {
  Count(__builtin_return_address(0));
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t n) {
  Count(__builtin_return_address(0));
  return __libc_realloc(p, n);
}
void* memalign(size_t alignment, size_t n) {
  Count(__builtin_return_address(0));
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(size_t alignment, size_t n) {
  Count(__builtin_return_address(0));
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, size_t alignment, size_t n) {
  Count(__builtin_return_address(0));
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void free(void* p) { __libc_free(p); }
}
#endif

namespace agrl::learn {
namespace {

using test::Reach1D;
using test::Task;

// The counter sees allocations at all (else a zero below would prove nothing).
TEST(Allocations, TheCounterSeesMallocAndNew) {
  if (!AGRL_COUNT_ALLOCATIONS) GTEST_SKIP() << "the sanitizers replace malloc";
  long long before = g_allocations.load();
  auto* p = new std::vector<int>(100);
  void* q = std::malloc(32);
  Eigen::MatrixXf m(50, 50);
  m.setZero();
  long long after = g_allocations.load();
  std::free(q);
  delete p;
  EXPECT_GE(after - before, 4);
  EXPECT_EQ(m.sum(), 0.0f);
}

std::vector<DemoTransition> Demos(int n, int obs_size, int action_size = 1, int atoms = 1) {
  std::vector<DemoTransition> d(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    d[i].atom_rho.assign(static_cast<size_t>(atoms + 1), -0.5);  // for counterfactual replay
    d[i].obs.assign(static_cast<size_t>(obs_size), 0.01f * static_cast<float>(i));
    d[i].next_obs.assign(static_cast<size_t>(obs_size), 0.01f * static_cast<float>(i + 1));
    d[i].action.assign(static_cast<size_t>(action_size), 0.5f);
    d[i].reward = -0.1f;
  }
  return d;
}

// Runs `trainer` and returns how many cycles without an evaluation it
// measured (after the first `skip`); the env steps of those that allocated
// go to *allocating.
int MeasureCycles(Trainer& trainer, int skip, std::vector<long long>* allocating) {
  long long mark = g_allocations.load();
  bool evaluated = true;
  int cycles = 0, measured = 0;
  allocating->reserve(1000);
  trainer.Run([&](const ProgressRow&) { evaluated = true; },
              [&] {
                long long now = g_allocations.load();
                if (!evaluated && cycles >= skip) {
                  ++measured;
                  if (now != mark) allocating->push_back(trainer.env_steps());
                }
                evaluated = false;
                ++cycles;
                mark = g_allocations.load();
                return false;
              });
  return measured;
}

struct Case {
  const char* name;
  bool prioritized, twin_critics;
  int n_step;
  bool crm = false, normalize_obs = false;
  double noise_theta = 1;
  bool q_filter = false;
  double lr_end = 1;
};

// Every cycle without an evaluation after the first few allocates nothing:
// exploration (the env, the product MDP, n-step returns), replay sampling,
// the agent's update and the priority updates.
TEST(Allocations, TrainingCyclesAllocateNothing) {
  if (!AGRL_COUNT_ALLOCATIONS) GTEST_SKIP() << "the sanitizers replace malloc";
  fsa::Formula phi = Task("F red");
  fsa::Automaton a = fsa::Automaton::Build(phi);
  for (Case k : {Case{"DDPG + PER (paper)", true, false, 1},
                 Case{"TD3, uniform, 3-step (fast)", false, true, 3},
                 Case{"CRM, PER, normalised, OU noise", true, true, 3, true, true, 0.15},
                 Case{"CRM, uniform, 1-step", false, true, 1, true, false, 1},
                 Case{"DDPG, Q-filter, decaying learning rates", true, false, 1, false, false, 1,
                      true, 0.1}}) {
    SCOPED_TRACE(k.name);
    Reach1D env;
    auto mdp = MakeProductMdp(env, a);
    TrainConfig c = Preset(k.twin_critics ? "fast" : "paper");
    c.prioritized = k.prioritized;
    c.agent.twin_critics = k.twin_critics;
    c.n_step = k.n_step;
    c.crm = k.crm;
    c.normalize_obs = k.normalize_obs;
    c.noise_theta = k.noise_theta;
    c.agent.q_filter = k.q_filter;
    c.lr_end = k.lr_end;
    c.total_steps = 3000;
    c.eval_every = 1000;
    c.warmup_steps = 200;
    c.bc_updates = 10;
    c.agent.critic_warmup = 50;  // the actor's update is in the measured cycles
    Trainer trainer(*mdp, phi, c, Demos(40, mdp->observation_size()));
    std::vector<long long> allocating;  // env steps of cycles that allocated
    int measured = MeasureCycles(trainer, 4, &allocating);
    EXPECT_GT(trainer.agent().updates(), 150);  // paper: 10 per cycle of 5 episodes
    EXPECT_GE(measured, 6);
    EXPECT_TRUE(allocating.empty())
        << allocating.size() << " of " << measured << " cycles allocated, the first at env step "
        << allocating.front();
  }
}

// The same on the arm (the world's step and reset, the forward kinematics,
// the features) with the fast preset's arm shape: 7 joint velocities, task
// 1's product. Bullet's collision pipeline allocates on its own when
// contact pairs appear (btCompoundCollisionAlgorithm); those are counted
// apart, and everything else must allocate nothing.
TEST(Allocations, ArmTrainingCyclesAllocateNothing) {
  if (!AGRL_COUNT_ALLOCATIONS) GTEST_SKIP() << "the sanitizers replace malloc";
  std::unique_ptr<sim::World> world = task::MakeWorld("arm", 100);
  task::Task task =
      task::LoadTask(AGRL_TEST_SOURCE_DIR "/assets/tasks/task1.yaml", world->feature_names());
  fsa::Automaton a = fsa::Automaton::Build(task.formula());
  task::WorldEnv env(world.get());
  auto mdp = MakeProductMdp(env, a);
  TrainConfig c = Preset("fast");
  c.total_steps = 5000;
  c.eval_every = 100000;  // only the first and the last
  c.eval_episodes = 2;
  c.warmup_steps = 500;
  c.bc_updates = 10;
  c.n_step = 5;
  c.agent.critic_warmup = 100;
  // Counterfactual replay, normalisation and correlated noise: the no-demo
  // presets' machinery, all in the measured cycles.
  c.crm = true;
  c.normalize_obs = true;
  c.noise_theta = 0.15;
  c.relabel = 0.5;  // hindsight relabelling of half the episodes
  Trainer trainer(
      *mdp, task.formula(), c,
      Demos(40, mdp->observation_size(), mdp->action_size(), static_cast<int>(a.atoms().size())));
  FindBulletAllocator();
  ASSERT_LT(g_bullet_begin, g_bullet_end) << "libLinearMath is not loaded";
  std::vector<long long> allocating;
  long long bullet_before = g_bullet_allocations.load();
  int measured = MeasureCycles(trainer, 2, &allocating);
  EXPECT_GE(measured, 5);
  EXPECT_GT(trainer.relabelled_episodes(), 5);
  EXPECT_TRUE(allocating.empty()) << allocating.size() << " of " << measured
                                  << " cycles allocated, the first at env step "
                                  << allocating.front();
  // Bullet's own (not ours): about 0.15 per env step.
  const long long bullet = g_bullet_allocations.load() - bullet_before;
  RecordProperty("bullet_allocations", std::to_string(bullet));
  std::printf("Bullet allocated %lld times over the run (%lld env steps and the evaluations)\n",
              bullet, trainer.env_steps());
}

}  // namespace
}  // namespace agrl::learn
