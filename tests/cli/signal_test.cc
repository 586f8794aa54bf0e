// Signals and kill -9: SIGINT, SIGTERM and SIGHUP during train, replay,
// demos generate and experiment each end the command cleanly (a message,
// exit status 2, every file whole or absent), and a training killed with
// SIGKILL at any moment resumes to the uninterrupted run's bytes.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tests/support/run.h"

namespace agrl {
namespace {

namespace fs = std::filesystem;
using testing::Agrl;
using testing::Background;
using testing::RunResult;
using testing::Src;

std::string Slurp(const fs::path& p) { return testing::Slurp(p.string()); }

int TempFiles(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) ++n;
  return n;
}

bool WaitForFile(const fs::path& p, Background& b, double seconds) {
  for (int i = 0; i < static_cast<int>(seconds * 100); ++i) {
    if (fs::exists(p)) return true;
    usleep(10000);
  }
  (void)b;
  return false;
}

// progress.csv without its wall-clock column (the 4th).
std::string ProgressWithoutSeconds(const fs::path& p) {
  std::istringstream in(Slurp(p));
  std::string line, out;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string cell;
    int i = 0;
    while (std::getline(cells, cell, ',')) {
      if (i++ != 3) out += cell + ",";
    }
    out += "\n";
  }
  return out;
}

// SIGUSR1: what a Slurm job asks for before its time limit (--signal).
const int kSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGUSR1};

std::string Name(int sig) {
  return sig == SIGINT    ? "SIGINT"
         : sig == SIGTERM ? "SIGTERM"
         : sig == SIGHUP  ? "SIGHUP"
                          : "SIGUSR1";
}

TEST(Signals, DuringTrainTheRunCheckpoints) {
  const fs::path dir = testing::TempDir();
  std::ofstream(dir / "ev.yaml") << "eval_every: 500\n";
  for (int sig : kSignals) {
    SCOPED_TRACE(Name(sig));
    const fs::path run = dir / Name(sig);
    Background b({testing::AgrlBinary(), "train", "--task", Src("assets/tasks/task1.yaml"), "--env",
                  "point", "--steps", "1000000", "--config", (dir / "ev.yaml").string(), "--out",
                  run.string()});
    ASSERT_TRUE(WaitForFile(run / "checkpoints" / "last.h5", b, 60));
    b.Signal(sig);
    RunResult r = b.Wait();
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("interrupted at "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("continue it with the same command and --resume"), std::string::npos)
        << r.err;
    EXPECT_EQ(TempFiles(run), 0);
    // The checkpoint is whole: the run resumes from it (and stops at once).
    RunResult e = Agrl({"train", "--task", Src("assets/tasks/task1.yaml"), "--env", "point",
                        "--steps", "1000000", "--config", (dir / "ev.yaml").string(), "--out",
                        run.string(), "--resume", "--stop-after", "1"});
    EXPECT_EQ(e.exit_code, 2) << e.err;
    EXPECT_NE(e.err.find("resuming " + run.string() + " at "), std::string::npos) << e.err;
    EXPECT_NE(e.err.find("stopped at "), std::string::npos) << e.err;
  }
  fs::remove_all(dir);
}

TEST(Signals, DuringReplayTheVideoHoldsTheFramesSoFar) {
  const fs::path dir = testing::TempDir();
  const fs::path demos = dir / "d.h5";
  ASSERT_EQ(Agrl({"demos", "generate", "--task", Src("assets/tasks/task2.yaml"), "--env", "point",
                  "--n", "20", "--out", demos.string()})
                .exit_code,
            0);
  for (int sig : kSignals) {
    SCOPED_TRACE(Name(sig));
    const fs::path video = dir / (Name(sig) + ".mp4");
    Background b(
        {testing::AgrlBinary(), "replay", demos.string(), "--all", "--out", video.string()});
    // The encoder's temporary file exists once frames are being written.
    bool writing = false;
    for (int i = 0; i < 3000 && !writing; ++i) {
      for (const auto& e : fs::directory_iterator(dir))
        writing = writing ||
                  e.path().filename().string().rfind(video.filename().string() + ".tmp.", 0) == 0;
      if (!writing) usleep(10000);
    }
    ASSERT_TRUE(writing);
    usleep(300000);
    b.Signal(sig);
    RunResult r = b.Wait();
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("interrupted: the video holds the frames written so far"),
              std::string::npos)
        << r.err;
    EXPECT_GE(testing::VideoFrames(video), 1);
    EXPECT_EQ(TempFiles(dir), 0);
  }
  fs::remove_all(dir);
}

TEST(Signals, DuringDemosGenerateNothingIsWritten) {
  const fs::path dir = testing::TempDir();
  for (int sig : kSignals) {
    SCOPED_TRACE(Name(sig));
    const fs::path out = dir / (Name(sig) + ".h5");
    Background b({testing::AgrlBinary(), "demos", "generate", "--task",
                  Src("assets/tasks/task2.yaml"), "--n", "100000", "--out", out.string()});
    usleep(1500000);  // past start-up: generating
    b.Signal(sig);
    RunResult r = b.Wait();
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(" of 100000 demonstrations; nothing written"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(TempFiles(dir), 0);
  }
  fs::remove_all(dir);
}

TEST(Signals, DuringExperimentEveryRunStopsAtACheckpoint) {
  const fs::path dir = testing::TempDir();
  for (int sig : kSignals) {
    SCOPED_TRACE(Name(sig));
    const fs::path out = dir / Name(sig);
    Background b({testing::AgrlBinary(), "experiment", "--env", "point", "--steps", "1000000",
                  "--seeds", "1", "--tasks", "1", "--methods", "ours,ours-no-demo", "--jobs", "2",
                  "--out", out.string()});
    const fs::path runs[] = {out / "runs" / "task1-ours-seed3",
                             out / "runs" / "task1-ours-no-demo-seed3"};
    for (const fs::path& run : runs)
      ASSERT_TRUE(WaitForFile(run / "checkpoints" / "last.h5", b, 120));
    b.Signal(sig);  // the experiment alone, as `kill PID` or a scheduler does
    RunResult r = b.Wait();
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find("interrupted: rerun with --resume to continue"), std::string::npos)
        << r.err;
    for (const fs::path& run : runs) {
      EXPECT_NE(r.out.find(run.filename().string() + ": interrupted after"), std::string::npos)
          << r.out;
      // Its training ended too: the run's lock is free.
      int fd = open((run / ".lock").c_str(), O_RDWR);
      ASSERT_GE(fd, 0);
      EXPECT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0) << run << " is still being written";
      close(fd);
      EXPECT_EQ(TempFiles(run), 0);
    }
  }
  fs::remove_all(dir);
}

// kill -9 at six moments of a training run (demonstrations, cloning,
// training, checkpoint writes): each resumed (or, killed before its first
// checkpoint, started again) ends in the uninterrupted run's final
// checkpoint and progress, byte for byte.
TEST(KillNine, AnyMomentResumesBitForBit) {
  const fs::path dir = testing::TempDir();
  std::ofstream(dir / "ev.yaml") << "eval_every: 500\n";
  auto args = [&](const fs::path& out) {
    return std::vector<std::string>{testing::AgrlBinary(),
                                    "train",
                                    "--task",
                                    Src("assets/tasks/task2.yaml"),
                                    "--env",
                                    "point",
                                    "--seed",
                                    "3",
                                    "--steps",
                                    "3000",
                                    "--config",
                                    (dir / "ev.yaml").string(),
                                    "--out",
                                    out.string()};
  };
  auto t0 = std::chrono::steady_clock::now();
  RunResult straight = testing::Run(args(dir / "straight"));
  ASSERT_EQ(straight.exit_code, 0) << straight.err;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string final_bytes = Slurp(dir / "straight" / "checkpoints" / "final.h5");
  const std::string progress = ProgressWithoutSeconds(dir / "straight" / "progress.csv");
  int resumed = 0;
  constexpr int kKills = 6;
  for (int k = 0; k < kKills; ++k) {
    SCOPED_TRACE("kill " + std::to_string(k));
    const fs::path run = dir / ("kill" + std::to_string(k));
    {
      Background b(args(run));
      std::this_thread::sleep_for(std::chrono::duration<double>(seconds * (k + 0.5) / kKills));
      b.Signal(SIGKILL);
      b.Wait();
    }
    std::vector<std::string> again = args(run);
    if (fs::exists(run / "checkpoints" / "last.h5")) {
      again.push_back("--resume");
      ++resumed;
    } else {
      fs::remove_all(run);  // nothing to resume: start again
    }
    RunResult r = testing::Run(again);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(Slurp(run / "checkpoints" / "final.h5"), final_bytes);
    EXPECT_EQ(ProgressWithoutSeconds(run / "progress.csv"), progress);
  }
  std::printf("kill -9 sweep: %d of %d kills resumed from a checkpoint\n", resumed, kKills);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace agrl
