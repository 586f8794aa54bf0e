// Fault injection: writes that fail (ENOSPC, EIO) at several points of
// every kind of output. Each time: a clear message naming the reason, an
// exit status that is not 0 and not a crash, the previous good file intact,
// and no temporary file left behind.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/run.h"

namespace agrl {
namespace {

namespace fs = std::filesystem;
using testing::RunResult;

std::string Slurp(const fs::path& p) { return testing::Slurp(p.string()); }

// A short fingerprint for messages (the files themselves are binary).
std::string Fingerprint(const std::string& bytes) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ULL;
  return std::to_string(bytes.size()) + " bytes, fnv " + std::to_string(h);
}

using testing::Agrl;
using testing::Src;

// agrl with writes to paths containing `match` failing from the `after`-th on.
RunResult Faulty(std::vector<std::string> args, const std::string& match, int after,
                 const std::string& err) {
  std::vector<std::string> cmd = {"env",
                                  std::string("LD_PRELOAD=") + AGRL_FAIL_WRITES,
                                  "AGRL_FAIL_MATCH=" + match,
                                  "AGRL_FAIL_AFTER=" + std::to_string(after),
                                  "AGRL_FAIL_ERRNO=" + err,
                                  testing::AgrlBinary()};
  cmd.insert(cmd.end(), args.begin(), args.end());
  return testing::Run(cmd);
}

int TempFiles(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) ++n;
  return n;
}

class Faults : public ::testing::Test {
 protected:
  void SetUp() override {
    if (AGRL_SANITIZED)
      GTEST_SKIP() << "the sanitizers' runtime must come first: no LD_PRELOAD shim";
    dir_ = testing::TempDir();
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  // Runs `args` with failing writes at each point; the file `kept` must stay
  // as it was and the message must give the reason.
  void Expect(const std::vector<std::string>& args, const std::string& match, const fs::path& kept,
              const std::vector<int>& points) {
    const std::string before = Slurp(kept);
    ASSERT_FALSE(before.empty()) << kept;
    for (const char* err : {"ENOSPC", "EIO"})
      for (int after : points) {
        RunResult r = Faulty(args, match, after, err);
        SCOPED_TRACE(match + " after " + std::to_string(after) + " " + err);
        EXPECT_NE(r.exit_code, 0) << r.out;
        EXPECT_LT(r.exit_code, 128) << "crashed: " << r.err.substr(0, 2000);
        const char* reason =
            std::string(err) == "EIO" ? "Input/output error" : "No space left on device";
        EXPECT_NE(r.err.find(reason), std::string::npos) << r.err.substr(0, 2000);
        EXPECT_EQ(Fingerprint(Slurp(kept)), Fingerprint(before)) << kept << " changed";
        EXPECT_EQ(TempFiles(kept.parent_path()), 0) << "a temporary file was left";
      }
  }
  std::string dir_;
};

TEST_F(Faults, CheckpointOfATrainingRun) {
  const fs::path run = fs::path(dir_) / "run";
  std::vector<std::string> args = {"train", "--task",    Src("assets/tasks/task1.yaml"),
                                   "--env", "point",     "--steps",
                                   "3000",  "--seed",    "1",
                                   "--out", run.string()};
  std::vector<std::string> first = args;
  first.insert(first.end(), {"--stop-after", "1000"});
  RunResult r = Agrl(first);
  ASSERT_EQ(r.exit_code, 2) << r.err;  // stopped, as if interrupted
  std::vector<std::string> resume = args;
  resume.push_back("--resume");
  Expect(resume, "last.h5.tmp.", run / "checkpoints" / "last.h5", {0, 2, 4});
  // The run still resumes from the good checkpoint.
  r = Agrl(resume);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(Faults, DemoFile) {
  const fs::path out = fs::path(dir_) / "demos.h5";
  std::vector<std::string> args = {"demos", "generate",  "--task", Src("assets/tasks/task2.yaml"),
                                   "--env", "point",     "--n",    "3",
                                   "--out", out.string()};
  ASSERT_EQ(Agrl(args).exit_code, 0);
  Expect(args, "demos.h5.tmp.", out, {0, 2, 4});
}

TEST_F(Faults, VideoPngAndCsv) {
  const fs::path demos = fs::path(dir_) / "d.h5";
  ASSERT_EQ(Agrl({"demos", "generate", "--task", Src("assets/tasks/task1.yaml"), "--env", "point",
                  "--n", "1", "--out", demos.string()})
                .exit_code,
            0);
  const fs::path video = fs::path(dir_) / "v.mp4";
  std::vector<std::string> replay = {"replay", demos.string(), "--size",
                                     "160x80", "--out",        video.string()};
  ASSERT_EQ(Agrl(replay).exit_code, 0);
  Expect(replay, "v.mp4.tmp.", video, {0, 1, 3});
  const fs::path png = fs::path(dir_) / "f.png";
  std::vector<std::string> render = {"render", "--task", Src("assets/tasks/task1.yaml"),
                                     "--env",  "point",  "--size",
                                     "160x80", "--out",  png.string()};
  ASSERT_EQ(Agrl(render).exit_code, 0);
  Expect(render, "f.png.tmp.", png, {0});  // one write: smaller than a 64 KiB piece
  const fs::path csv = fs::path(dir_) / "e.csv";
  std::vector<std::string> rollout = {
      "rollout", "--task", Src("assets/tasks/task1.yaml"), "--env", "point", "--csv", csv.string()};
  ASSERT_EQ(Agrl(rollout).exit_code, 0);
  Expect(rollout, "e.csv.tmp.", csv, {0});
}

// Figures are written by gnuplot, which the shim cannot reach (glibc's
// stdio does not call the interposed write) and which exits 0 after a
// failed write: a real full disk, a small tmpfs, where the test may mount
// one (root).
TEST(FullDisk, FiguresAreWholeOrNotReplaced) {
  const fs::path dir = testing::TempDir();
  const fs::path mnt = dir / "mnt";
  fs::create_directories(mnt);
  if (geteuid() != 0 ||
      testing::Run({"mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", mnt.string()}).exit_code !=
          0) {
    fs::remove_all(dir);
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  }
  struct Unmount {
    fs::path dir, mnt;
    ~Unmount() {
      testing::Run({"umount", mnt.string()});
      fs::remove_all(dir);
    }
  } unmount{dir, mnt};
  const fs::path run = dir / "run";
  ASSERT_EQ(Agrl({"train", "--task", Src("assets/tasks/task1.yaml"), "--env", "point", "--steps",
                  "1000", "--out", run.string()})
                .exit_code,
            0);
  const fs::path fig = mnt / "f.png";
  ASSERT_EQ(Agrl({"plot", run.string(), "--out", fig.string()}).exit_code, 0);
  const std::string png = Slurp(fig), svg = Slurp(mnt / "f.svg");
  for (int free_kib : {0, 4, 12, 20}) {  // the PNG is 25 KiB
    SCOPED_TRACE(std::to_string(free_kib) + " KiB free");
    fs::remove(mnt / "filler");
    RunResult df = testing::Run({"df", "-k", "--output=avail", mnt.string()});
    long avail = std::stol(df.out.substr(df.out.find('\n') + 1));
    if (avail > free_kib)
      testing::Run({"dd", "if=/dev/zero", "of=" + (mnt / "filler").string(), "bs=1k",
                    "count=" + std::to_string(avail - free_kib)});
    RunResult r = Agrl({"plot", run.string(), "--out", fig.string()});
    EXPECT_NE(r.exit_code, 0) << r.out;
    EXPECT_LT(r.exit_code, 128) << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
    EXPECT_EQ(Fingerprint(Slurp(fig)), Fingerprint(png));
    EXPECT_EQ(Fingerprint(Slurp(mnt / "f.svg")), Fingerprint(svg));
    EXPECT_EQ(TempFiles(mnt), 0);
    // Every other output refuses the same way.
    RunResult render =
        Agrl({"render", "--task", Src("assets/tasks/task1.yaml"), "--env", "point", "--size",
              "960x720", "--out", (mnt / "r.png").string()});  // about 31 KiB
    EXPECT_NE(render.exit_code, 0);
    EXPECT_LT(render.exit_code, 128);
    EXPECT_NE(render.err.find("No space left on device"), std::string::npos) << render.err;
    EXPECT_FALSE(fs::exists(mnt / "r.png"));
  }
}

}  // namespace
}  // namespace agrl

namespace agrl {
namespace {

// Bit flips in a checkpoint or a demo file: refused with a message, or (a
// flip in unused bytes) read back to the same result, never silently into
// a different one.
TEST(Integrity, BitFlipsAreRefusedNotRead) {
  const fs::path dir = testing::TempDir();
  const fs::path run = dir / "run";
  RunResult r = Agrl({"train", "--task", Src("assets/tasks/task1.yaml"), "--env", "point",
                      "--steps", "1500", "--seed", "2", "--out", run.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path ck = run / "checkpoints" / "final.h5";
  const std::string good = Slurp(ck);
  RunResult base = Agrl({"eval", run.string(), "--episodes", "2", "--json"});
  ASSERT_EQ(base.exit_code, 0) << base.err;
  const std::string demos = Slurp(run / "demos.h5");
  RunResult dbase = Agrl({"demos", "info", (run / "demos.h5").string(), "--json"});
  ASSERT_EQ(dbase.exit_code, 0);
  uint64_t x = 12345;
  auto next = [&] { return x = x * 6364136223846793005ULL + 1442695040888963407ULL; };
  int refused = 0, same = 0;
  for (int i = 0; i < 24; ++i) {
    std::string bad = good;
    bad[static_cast<size_t>((next() >> 16) % bad.size())] ^=
        static_cast<char>(1 << (next() >> 60) % 8);
    { std::ofstream(ck, std::ios::binary | std::ios::trunc) << bad; }
    RunResult e = Agrl({"eval", run.string(), "--episodes", "2", "--json"});
    EXPECT_LT(e.exit_code, 128) << "crashed";
    if (e.exit_code != 0) {
      ++refused;
      EXPECT_NE(e.err.find(ck.string()), std::string::npos) << e.err;
    } else {
      ++same;
      EXPECT_EQ(e.out, base.out) << "a flipped checkpoint was read into another policy";
    }
    std::string dbad = demos;
    dbad[static_cast<size_t>((next() >> 16) % dbad.size())] ^=
        static_cast<char>(1 << (next() >> 60) % 8);
    { std::ofstream(dir / "d.h5", std::ios::binary | std::ios::trunc) << dbad; }
    RunResult d = Agrl({"demos", "info", (dir / "d.h5").string(), "--json"});
    EXPECT_LT(d.exit_code, 128) << "crashed";
    if (d.exit_code == 0) {
      EXPECT_EQ(d.out, dbase.out) << "a flipped demo file was read into other data";
    }
  }
  // eval reads the policy only: flips elsewhere (critics, optimiser state) are
  // not read at all and give the same result.
  EXPECT_GT(refused, 0) << same << " flips read back the same";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace agrl

namespace agrl {
namespace {

// A kill -9 leaves `<file>.tmp.<pid>`; the next write of that file by a
// live process removes it (a live process's temporary is left alone).
TEST(Integrity, StaleTemporariesAreRemoved) {
  const fs::path dir = testing::TempDir();
  const fs::path csv = dir / "e.csv";
  { std::ofstream(dir / "e.csv.tmp.999999999") << "stale"; }  // no such pid
  { std::ofstream(dir / ("e.csv.tmp." + std::to_string(getppid()))) << "live"; }
  RunResult r = Agrl({"rollout", "--task", Src("assets/tasks/task1.yaml"), "--env", "point",
                      "--csv", csv.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "e.csv.tmp.999999999"));
  EXPECT_TRUE(fs::exists(dir / ("e.csv.tmp." + std::to_string(getppid()))));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace agrl
