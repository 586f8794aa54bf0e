// learn: the training loop's hot path does not allocate. This binary
// replaces malloc and friends (forwarding to glibc's) with counting
// versions, so it sees Eigen's, the standard library's and operator new's
// allocations alike. A training cycle (exploration episodes, then the
// updates: replay sampling, DDPG or TD3, priority updates) that runs no
// evaluation must allocate nothing once the first cycles have sized the
// buffers. Not under the sanitizers, which own malloc themselves.

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstring>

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
}  // namespace

#if AGRL_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void __libc_free(void*);

void* malloc(size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void* memalign(size_t alignment, size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(size_t alignment, size_t n) { return memalign(alignment, n); }
int posix_memalign(void** out, size_t alignment, size_t n) {
  void* p = memalign(alignment, n);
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

std::vector<DemoTransition> Demos(int n, int obs_size) {
  std::vector<DemoTransition> d(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    d[i].obs.assign(static_cast<size_t>(obs_size), 0.01f * static_cast<float>(i));
    d[i].next_obs.assign(static_cast<size_t>(obs_size), 0.01f * static_cast<float>(i + 1));
    d[i].action = {0.5f};
    d[i].reward = -0.1f;
  }
  return d;
}

struct Case {
  const char* name;
  bool prioritized, twin_critics;
  int n_step;
};

// Every cycle without an evaluation after the first few allocates nothing:
// exploration (the env, the product MDP, n-step returns), replay sampling,
// the agent's update and the priority updates.
TEST(Allocations, TrainingCyclesAllocateNothing) {
  if (!AGRL_COUNT_ALLOCATIONS) GTEST_SKIP() << "the sanitizers replace malloc";
  fsa::Formula phi = Task("F red");
  fsa::Automaton a = fsa::Automaton::Build(phi);
  for (Case k : {Case{"DDPG + PER (paper)", true, false, 1}, Case{"TD3, uniform, 3-step (fast)", false, true, 3}}) {
    SCOPED_TRACE(k.name);
    Reach1D env;
    auto mdp = MakeProductMdp(env, a);
    TrainConfig c = Preset(k.twin_critics ? "fast" : "paper");
    c.prioritized = k.prioritized;
    c.agent.twin_critics = k.twin_critics;
    c.n_step = k.n_step;
    c.total_steps = 3000;
    c.eval_every = 1000;
    c.warmup_steps = 200;
    c.bc_updates = 10;
    c.agent.critic_warmup = 50;  // the actor's update is in the measured cycles
    Trainer trainer(*mdp, phi, c, Demos(40, mdp->observation_size()));
    long long mark = g_allocations.load();
    bool evaluated = true;
    int cycles = 0, measured = 0;
    std::vector<long long> allocating;  // env steps of cycles that allocated
    allocating.reserve(1000);
    trainer.Run([&](const ProgressRow&) { evaluated = true; },
                [&] {
                  long long now = g_allocations.load();
                  if (!evaluated && cycles >= 4) {
                    ++measured;
                    if (now != mark) allocating.push_back(trainer.env_steps());
                  }
                  evaluated = false;
                  ++cycles;
                  mark = g_allocations.load();
                  return false;
                });
    EXPECT_GT(trainer.agent().updates(), 200);  // paper: 10 per cycle of 5 episodes
    EXPECT_GE(measured, 6);
    EXPECT_TRUE(allocating.empty()) << allocating.size() << " of " << measured
                                    << " cycles allocated, the first at env step " << allocating.front();
  }
}

}  // namespace
}  // namespace agrl::learn
