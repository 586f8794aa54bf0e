#include "app/task/task_env.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "app/task/io.h"
#include "app/task/task.h"
#include "app/task/worlds.h"
#include "fsa/robustness.h"

namespace agrl::task {

struct TaskEnv::Impl {
  std::unique_ptr<TaskSetup> s;
  std::unique_ptr<fsa::AtomEvaluator> atoms;
  std::unique_ptr<fsa::RobustnessEvaluator> robustness;
  media::RecorderOptions render_options;
  std::unique_ptr<media::Recorder> recorder;
  render::Image frame;
  std::vector<double> features, rho, history;  // history: (horizon + 1) x features, row-major
  std::vector<double> rewards;                 // the episode's, for the overlay's chart
  int nf = 0, steps = 0, q = 0, previous_q = 0;
  double last_reward = 0;
  bool reset = false, done = false;

  void ReadState() {
    s->world->Features(features.data());
    uint64_t letter = 0;
    atoms->Evaluate(features.data(), rho.data(), &letter);
    std::copy(features.begin(), features.end(),
              history.begin() + static_cast<std::ptrdiff_t>(steps) * nf);
  }
};

TaskEnv::TaskEnv(const std::string& task_path, const TaskEnvOptions& o)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.s = MakeTaskSetup(task_path, o);
  const sim::World& world = *m.s->world;
  m.atoms = std::make_unique<fsa::AtomEvaluator>(m.s->automaton->atoms(), world.feature_names());
  m.robustness =
      std::make_unique<fsa::RobustnessEvaluator>(m.s->task.formula(), world.feature_names());
  m.render_options = o.render;
  m.nf = static_cast<int>(world.feature_names().size());
  m.features.resize(static_cast<size_t>(m.nf));
  m.rho.resize(m.s->automaton->atoms().size() + 1);
  m.history.resize(static_cast<size_t>(world.horizon() + 1) * static_cast<size_t>(m.nf));
  m.rewards.reserve(static_cast<size_t>(world.horizon()));
}

TaskEnv::~TaskEnv() = default;
TaskEnv::TaskEnv(TaskEnv&&) noexcept = default;

int TaskEnv::observation_size() const { return impl_->s->mdp->observation_size(); }
int TaskEnv::action_size() const { return impl_->s->mdp->action_size(); }
double TaskEnv::action_limit() const { return impl_->s->mdp->action_limit(); }
int TaskEnv::horizon() const { return impl_->s->world->horizon(); }

void TaskEnv::Reset(uint64_t seed) {
  Impl& m = *impl_;
  m.s->mdp->Reset(seed, false);
  m.steps = 0;
  m.q = m.previous_q = m.s->mdp->q();
  m.last_reward = 0;
  m.rewards.clear();
  m.reset = true;
  m.done = false;
  m.ReadState();
}

TaskEnvStep TaskEnv::Step(const double* action) {
  Impl& m = *impl_;
  if (!m.reset) throw EnvUsageError("step() before reset(): call reset() first");
  if (m.done) throw EnvUsageError("step() after the episode ended: call reset() first");
  for (int i = 0; i < action_size(); ++i)
    if (!std::isfinite(action[i]))
      throw EnvUsageError("action[" + std::to_string(i) + "] is " + std::to_string(action[i]) +
                          ": expected a finite number");
  learn::Transition t = m.s->mdp->Step(action);
  ++m.steps;
  m.previous_q = m.q;
  m.q = m.s->mdp->q();
  m.last_reward = t.reward;
  m.rewards.push_back(t.reward);
  m.done = t.done;
  m.ReadState();
  TaskEnvStep out;
  out.reward = t.reward;
  out.success = t.success;
  out.terminated = t.terminal;
  out.truncated = t.done && !t.terminal;
  return out;
}

void TaskEnv::Observe(double* observation) const { impl_->s->mdp->Observe(observation); }
bool TaskEnv::done() const { return impl_->done; }
bool TaskEnv::stepping() const { return impl_->reset && !impl_->done; }
int TaskEnv::steps() const { return impl_->steps; }
int TaskEnv::q() const { return impl_->q; }
int TaskEnv::previous_q() const { return impl_->previous_q; }
std::span<const double> TaskEnv::atom_rho() const {
  return {impl_->rho.data(), impl_->s->automaton->atoms().size()};
}
std::span<const double> TaskEnv::features() const { return impl_->features; }
const std::vector<std::string>& TaskEnv::feature_names() const {
  return impl_->s->world->feature_names();
}

double TaskEnv::robustness_so_far() {
  Impl& m = *impl_;
  if (!m.reset) throw EnvUsageError("robustness before reset(): call reset() first");
  fsa::Trace prefix =
      fsa::Trace::View(m.s->world->feature_names(), m.history.data(), m.steps + 1, m.nf, 1);
  return m.robustness->Robustness(prefix);
}

const Task& TaskEnv::task() const { return impl_->s->task; }
const fsa::Automaton& TaskEnv::automaton() const { return *impl_->s->automaton; }
const sim::World& TaskEnv::world() const { return *impl_->s->world; }

const render::Image& TaskEnv::Render(bool overlay) {
  Impl& m = *impl_;
  if (!m.reset) throw EnvUsageError("render() before reset(): call reset() first");
  if (!m.recorder)
    m.recorder = std::make_unique<media::Recorder>(*m.s->world, *m.s->automaton, m.render_options);
  if (!overlay) {
    m.frame = m.recorder->View(*m.s->world);
    return m.frame;
  }
  media::StepInfo info;
  info.step = m.steps;
  info.q = m.q;
  if (m.steps > 0) info.from = m.previous_q, info.to = m.q;
  info.reward = m.last_reward;
  info.robustness = robustness_so_far();
  info.atom_rho.assign(m.rho.begin(),
                       m.rho.begin() + static_cast<std::ptrdiff_t>(m.s->automaton->atoms().size()));
  m.frame = m.recorder->Compose(*m.s->world, info, m.rewards);
  return m.frame;
}

// The vector: a pool of threads that wait for a generation number to change,
// each stepping the environments i with i % threads == its index (the
// caller's thread is index 0).
struct VectorTaskEnv::Impl {
  std::vector<TaskEnv> envs;
  std::vector<std::mt19937_64> seeds;  // each environment's sequence of episode seeds
  std::vector<std::thread> workers;
  std::mutex mu;
  std::condition_variable wake, finished;
  long long generation = 0;
  int pending = 0;
  bool quit = false;
  const double* actions = nullptr;
  Batch out{};
  std::vector<std::exception_ptr> errors;
  int obs = 0, act = 0, threads = 1;

  void Work(int w) {
    const int n = static_cast<int>(envs.size());
    for (int i = w; i < n; i += threads) {
      TaskEnv& e = envs[static_cast<size_t>(i)];
      double* o = out.observations + static_cast<std::ptrdiff_t>(i) * obs;
      TaskEnvStep s = e.Step(actions + static_cast<std::ptrdiff_t>(i) * act);
      out.rewards[i] = s.reward;
      out.terminated[i] = s.terminated;
      out.truncated[i] = s.truncated;
      out.success[i] = s.success;
      out.q[i] = e.q();
      if (e.done()) {
        e.Observe(out.final_observations + static_cast<std::ptrdiff_t>(i) * obs);
        e.Reset(seeds[static_cast<size_t>(i)]());
      }
      e.Observe(o);
    }
  }

  void Loop(int w) {
    long long seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mu);
        wake.wait(lock, [&] { return quit || generation != seen; });
        if (quit) return;
        seen = generation;
      }
      try {
        Work(w);
      } catch (...) {
        errors[static_cast<size_t>(w)] = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mu);
      if (--pending == 0) finished.notify_one();
    }
  }
};

VectorTaskEnv::VectorTaskEnv(const std::string& task_path, int n, int threads,
                             const TaskEnvOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (n < 1 || n > 4096)
    throw InputError("error: a vector of " + std::to_string(n) +
                     " environments: expected 1 to 4096");
  if (threads < 1 || threads > 256)
    throw InputError("error: " + std::to_string(threads) + " threads: expected 1 to 256");
  Impl& m = *impl_;
  m.threads = std::min(threads, n);
  for (int i = 0; i < n; ++i) m.envs.emplace_back(task_path, options);
  m.seeds.resize(static_cast<size_t>(n));
  m.obs = m.envs[0].observation_size();
  m.act = m.envs[0].action_size();
  m.errors.resize(static_cast<size_t>(m.threads));
  for (int w = 1; w < m.threads; ++w) m.workers.emplace_back([this, w] { impl_->Loop(w); });
}

VectorTaskEnv::~VectorTaskEnv() {
  {
    std::lock_guard<std::mutex> lock(impl_->mu);
    impl_->quit = true;
  }
  impl_->wake.notify_all();
  for (std::thread& t : impl_->workers) t.join();
}

int VectorTaskEnv::size() const { return static_cast<int>(impl_->envs.size()); }
int VectorTaskEnv::threads() const { return impl_->threads; }
int VectorTaskEnv::observation_size() const { return impl_->obs; }
int VectorTaskEnv::action_size() const { return impl_->act; }
const TaskEnv& VectorTaskEnv::env(int i) const { return impl_->envs.at(static_cast<size_t>(i)); }

void VectorTaskEnv::Reset(const uint64_t* seeds, double* observations) {
  Impl& m = *impl_;
  for (size_t i = 0; i < m.envs.size(); ++i) {
    m.seeds[i].seed(seeds[i]);
    m.envs[i].Reset(seeds[i]);
    m.envs[i].Observe(observations + static_cast<std::ptrdiff_t>(i) * m.obs);
  }
}

void VectorTaskEnv::Step(const double* actions, const Batch& out) {
  Impl& m = *impl_;
  // Misuse is refused before any environment moves, so that the batch
  // stays whole.
  if (!m.envs[0].stepping()) throw EnvUsageError("step() before reset(): call reset() first");
  const size_t total = m.envs.size() * static_cast<size_t>(m.act);
  for (size_t i = 0; i < total; ++i)
    if (!std::isfinite(actions[i]))
      throw EnvUsageError("actions[" + std::to_string(i / static_cast<size_t>(m.act)) + "][" +
                          std::to_string(i % static_cast<size_t>(m.act)) + "] is " +
                          std::to_string(actions[i]) + ": expected a finite number");
  {
    std::lock_guard<std::mutex> lock(m.mu);
    m.actions = actions;
    m.out = out;
    std::fill(m.errors.begin(), m.errors.end(), nullptr);
    m.pending = m.threads;
    ++m.generation;
  }
  m.wake.notify_all();
  try {
    m.Work(0);
  } catch (...) {
    m.errors[0] = std::current_exception();
  }
  {
    std::unique_lock<std::mutex> lock(m.mu);
    if (--m.pending > 0) m.finished.wait(lock, [&] { return m.pending == 0; });
  }
  for (const std::exception_ptr& e : m.errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace agrl::task
