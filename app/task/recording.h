#pragma once
// Recording: per-step overlay values of an episode, the automaton picture,
// and `agrl replay|filmstrip|render` as functions.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/task/demos.h"
#include "fsa/automaton.h"
#include "media/media.h"
#include "sim/demo_file.h"
#include "sim/world.h"

namespace agrl::task {

/// q, the edge taken, the reward r_{t-1} = rho(s_t, D_{q_{t-1}}), the
/// robustness so far and each atom's robustness, for every state.
std::vector<media::StepInfo> AnnotateEpisode(const fsa::Automaton& a, fsa::Formula phi,
                                             const std::vector<std::string>& names,
                                             const Eigen::MatrixXd& features);

/// AnnotateEpisode's last entry alone: the automaton run over every step and
/// one pass of the robustness over the whole trace, O(|phi| n) time and
/// memory linear in n (what a live view needs each frame).
media::StepInfo AnnotateLastStep(const fsa::Automaton& a, fsa::Formula phi,
                                 const std::vector<std::string>& names,
                                 const Eigen::MatrixXd& features);

/// Rows of equal length as a matrix (features or states per step).
Eigen::MatrixXd RowsMatrix(const std::vector<std::vector<double>>& rows, int cols);

/// The automaton picture (`agrl fsa --png`, a run's automaton.png).
void WriteAutomatonPng(const fsa::Automaton& a, const std::string& path);

/// How the recording commands render: frame size WxH, camera, frame rate.
struct RecorderFlags {
  std::string size = "960x480";
  std::string camera = "iso";
  int fps = 20;
  /// InputError for a bad size or camera (before anything is rendered).
  media::RecorderOptions Options() const;
};

/// A demonstration file opened for playback: its demonstrations, the world
/// they were recorded in (the recorded scene, or the paper's for files from
/// before scenes), their task and automaton.
struct DemoSource {
  sim::DemoFile file;
  std::unique_ptr<sim::World> world;
  std::unique_ptr<FileTask> task;
  fsa::Formula phi;
  std::unique_ptr<fsa::Automaton> automaton;
};
/// InputError, naming `path`, for a file that is not a demonstration file
/// or whose features are not its recorded scene's.
std::unique_ptr<DemoSource> OpenDemos(const std::string& path);
/// `n` when d holds demonstration n; else InputError for `--demo n`.
int CheckDemoIndex(const DemoSource& d, int n, const std::string& path);

/// `agrl replay`: demonstrations (one, or all) as an annotated video.
void RunReplay(const std::string& path, int demo, bool all, const std::string& out,
               const RecorderFlags& flags);

/// `agrl filmstrip`: the frames where a demonstration's automaton changes state.
void RunFilmstrip(const std::string& path, int demo, const std::string& out,
                  const RecorderFlags& flags);

/// `agrl render`: one annotated frame of a task's world after a reset.
void RunRenderFrame(const std::string& task_path, const std::string& env_flag, uint64_t seed,
                    const std::string& out, const RecorderFlags& flags);

}  // namespace agrl::task
