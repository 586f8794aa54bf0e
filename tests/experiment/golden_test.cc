// The paper's results, bit for bit: hashes of generated demonstrations
// (every number the demonstrator and the worlds produce) and of the networks
// after a short training run, on the arm and the point world. A change that
// alters any of these numbers breaks the paper's table and must say why in
// its commit (git log -p on this file tells each change and its reason).
//
// Floating-point results depend on the instruction set the build targets
// (Eigen's kernels differ by SIMD width), so the hashes are per -march.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "learn/checkpoint.h"
#include "sim/demo_file.h"
#include "tests/support/run.h"

namespace agrl::experiment {
namespace {

namespace fs = std::filesystem;
using testing::RunResult;

using testing::Agrl;
using testing::Src;

struct Fnv {
  uint64_t h = 1469598103934665603ULL;
  void Bytes(const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  }
  template <class M>
  void Matrix(const M& m) {
    // Row by row: independent of the storage order.
    for (int r = 0; r < m.rows(); ++r)
      for (int c = 0; c < m.cols(); ++c) {
        auto v = m(r, c);
        Bytes(&v, sizeof v);
      }
  }
};

uint64_t DemoHash(const std::string& path) {
  sim::DemoFile f = sim::ReadDemoFile(path);
  Fnv h;
  for (const auto& d : f.demos) {
    h.Matrix(d.observations);
    h.Matrix(d.actions);
    h.Matrix(d.states);
    h.Matrix(d.features);
    h.Matrix(d.rewards);
    h.Matrix(d.q);
  }
  return h.h;
}

uint64_t NetworkHash(const std::string& path) {
  learn::CheckpointMeta m = learn::ReadCheckpointMeta(path);
  learn::AgentConfig ac;
  learn::Agent agent(m.obs_size, m.action_size, ac, 0);
  learn::LoadCheckpoint(path, &agent, &m, /*policy_only=*/true);
  Fnv h;  // the policy: it depends on every critic update before it
  h.Bytes(agent.actor.params().data(),
          sizeof(float) * static_cast<size_t>(agent.actor.params().size()));
  return h.h;
}

std::string Hex(uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

// name -> hash, for the instruction set of this build.
const std::map<std::string, std::string>& Golden() {
  static const std::map<std::string, std::map<std::string, std::string>> all = {
      // Recorded with AGRL_ARCH=x86-64-v3 on an AVX-512 machine: the same
      // code a v3 machine's build runs (Eigen is compiled in; what chooses at
      // run time, Bullet's solver rows and libm, picks its FMA paths on both).
      {"x86-64-v3",
       {{"demos_arm_task1", "f52bedddd2c35718"},
        {"demos_point_task2", "ab051032bcbb222f"},
        {"train_arm_task1", "1684e5e10b8d9539"},
        {"train_point_task2", "c695f59c691e7d2d"}}},
      {"x86-64-v4",
       {{"demos_arm_task1", "0c80c8c0011e81fa"},
        {"demos_point_task2", "ab051032bcbb222f"},
        {"train_arm_task1", "90ff0643da87868f"},
        {"train_point_task2", "fa9b35027bb7bca7"}}},
  };
  static const std::map<std::string, std::string> none;
  auto it = all.find(AGRL_MARCH);
  return it == all.end() ? none : it->second;
}

void Check(const std::string& name, uint64_t got) {
  auto it = Golden().find(name);
  if (it == Golden().end()) {
    std::printf("%s: %s (no golden value for -march=%s)\n", name.c_str(), Hex(got).c_str(),
                AGRL_MARCH);
    return;
  }
  EXPECT_EQ(Hex(got), it->second) << name;
}

// A macro, not a function: GTEST_SKIP returns from the function it is in.
#define AGRL_SKIP_WITHOUT_GOLDENS() \
  if (Golden().empty()) GTEST_SKIP() << "no golden values for -march=" << AGRL_MARCH

TEST(Golden, PaperDemonstrations) {
  AGRL_SKIP_WITHOUT_GOLDENS();
  std::string tmp = testing::TempDir();
  RunResult arm = Agrl({"demos", "generate", "--task", Src("assets/tasks/task1.yaml"), "--n", "3",
                        "--seed", "5", "--out", tmp + "/arm.h5"});
  ASSERT_EQ(arm.exit_code, 0) << arm.err;
  Check("demos_arm_task1", DemoHash(tmp + "/arm.h5"));
  RunResult point = Agrl({"demos", "generate", "--task", Src("assets/tasks/task2.yaml"), "--env",
                          "point", "--n", "5", "--seed", "2", "--out", tmp + "/point.h5"});
  ASSERT_EQ(point.exit_code, 0) << point.err;
  Check("demos_point_task2", DemoHash(tmp + "/point.h5"));
  fs::remove_all(tmp);
}

TEST(Golden, PaperTrainingRuns) {
  AGRL_SKIP_WITHOUT_GOLDENS();
  std::string tmp = testing::TempDir();
  {
    std::ofstream cfg(tmp + "/short.yaml");
    // few_demos_below 0: the settings of many demonstrations (the quick
    // experiment's 200), with only a few generated to keep the test short.
    cfg << "bc_updates: 300\ncritic_warmup: 200\neval_every: 1000\neval_episodes: "
           "2\nfew_demos_below: 0\n";
  }
  RunResult arm =
      Agrl({"train", "--task", Src("assets/tasks/task1.yaml"), "--seed", "4", "--steps", "1500",
            "--num-demos", "6", "--config", tmp + "/short.yaml", "--out", tmp + "/arm"});
  ASSERT_EQ(arm.exit_code, 0) << arm.err;
  Check("train_arm_task1", NetworkHash(tmp + "/arm/checkpoints/final.h5"));
  RunResult point = Agrl({"train", "--task", Src("assets/tasks/task2.yaml"), "--env", "point",
                          "--seed", "2", "--steps", "3000", "--num-demos", "10", "--config",
                          tmp + "/short.yaml", "--out", tmp + "/point"});
  ASSERT_EQ(point.exit_code, 0) << point.err;
  Check("train_point_task2", NetworkHash(tmp + "/point/checkpoints/final.h5"));
  fs::remove_all(tmp);
}

}  // namespace
}  // namespace agrl::experiment
