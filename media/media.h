#pragma once
// What a user of agrl watches: the robot world rendered offscreen, the
// task's automaton beside it with the current state highlighted, text and
// charts; written as H.264 MP4 (or one PNG frame, or a filmstrip).
// Frames are render::Image (RGB, top-down); no OpenCV type in this header.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "base/error.h"
#include "fsa/automaton.h"
#include "render/renderer.h"
#include "sim/world.h"

namespace agrl::media {

/// Bad user input for media (a camera name, a size, an output path).
class MediaError : public base::Error {
 public:
  explicit MediaError(const std::string& message) : base::Error(message, 0, 2, "error: ") {}
};

/// Camera presets: "iso" (default), "front", "side", "top": the paper's
/// views of its scene.
render::Camera NamedCamera(const std::string& name);
const std::vector<std::string>& CameraNames();

/// What a scene's cameras frame: the robot at home (its visual geometry;
/// the point robot's bounds) and every region, its sample box and extent
/// included. World frame.
void FrameBox(const sim::World& world, Eigen::Vector3d* lo, Eigen::Vector3d* hi);
/// The paper's scene's FrameBox (Baxter at its home, the three disks'
/// sample box), which the presets frame as they are.
inline constexpr double kPaperFrameLo[3] = {-0.15000000596046448, -0.2, -0.40000000298023225};
inline constexpr double kPaperFrameHi[3] = {0.9, 0.45, 0.70015188260320949};
/// The view `name` of the world's scene: a preset framed for it (the
/// paper's view moved and scaled from the paper's FrameBox onto this one,
/// then drawn back until the whole box is in view; the paper's scene keeps
/// the preset exactly), with what the scene's `camera:` entry of that name
/// gives; or a view of the scene's own. MediaError listing the views.
render::Camera SceneCamera(const std::string& name, const sim::World& world);

/// Parses "WxH" (even, positive, at most 4096); MediaError otherwise.
void ParseSize(const std::string& text, int* width, int* height);

/// What the overlay shows for one step.
struct StepInfo {
  int step = 0;
  int q = 0;                     ///< automaton state after reading this state
  int from = -1, to = -1;        ///< the edge just taken (from == to for a self-loop; -1 none)
  double reward = 0;             ///< r = rho(s, D_q_prev): the FSA reward
  double robustness = 0;         ///< rho(phi, 0, t): robustness so far
  std::vector<double> atom_rho;  ///< each atom's robustness at this state
  std::string caption;           ///< e.g. "demo 3 of 50"; a line each ('\n'), "failed: ..." in red
};

struct RecorderOptions {
  int width = 960, height = 480;  ///< the whole frame; the world view takes the left 4:3
  int fps = 20;
  std::string camera = "iso";
  int samples = 4;
  int shadow_map = 2048;
};

/// sim state -> render::Scene -> frame -> overlay -> video: one path for
/// demonstration playback, training evaluations and policy evaluation.
class Recorder {
 public:
  /// MediaError for a bad camera or size; render::RenderError without a context.
  Recorder(const sim::World& world, const fsa::Automaton& automaton,
           const RecorderOptions& options);
  ~Recorder();

  /// Starts a video; fails before any rendering when `path` cannot be written.
  void Begin(const std::string& path);
  /// Renders the world as it is now with the overlay and appends the frame.
  void Frame(const sim::World& world, const StepInfo& info);
  /// Finishes the file (moov atom first) and moves it to its final name.
  /// Returns the number of frames.
  int Finish();
  /// Drops a video in progress (the temporary file is removed).
  void Abort();

  /// The annotated frame without writing video.
  render::Image Compose(const sim::World& world, const StepInfo& info);
  /// The same with the reward chart drawn from `rewards` (the episode's so
  /// far), not from the frames composed before.
  render::Image Compose(const sim::World& world, const StepInfo& info,
                        std::span<const double> rewards);
  /// The world view alone (view size).
  render::Image View(const sim::World& world);
  /// The automaton picture alone, `q` filled (-1: none).
  render::Image AutomatonPicture(int width, int height, int q, int from, int to);

  /// Frames at which the automaton changes state, side by side with the
  /// automaton (the paper's Figure 4), written as PNG.
  void AddFilmstripFrame(const sim::World& world, const StepInfo& info);
  void WriteFilmstrip(const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The automaton alone, laid out by graphviz, `q` filled (-1: none).
render::Image AutomatonImage(const fsa::Automaton& a, int width, int height, int q = -1);

/// Writes a PNG (atomically); MediaError when it cannot.
void WritePng(const std::string& path, const render::Image& image);
/// Reads a PNG (tests); empty image when it cannot.
render::Image ReadPng(const std::string& path);

/// The last frame of a video (RGB); an empty image when it cannot be read.
render::Image LastVideoFrame(const std::string& path);

/// Moves the moov atom of an MP4 before its mdat so browsers can stream it;
/// rewrites the chunk offsets. No-op when it is already first.
void FastStart(const std::string& path);

/// SIGINT and SIGTERM set a flag instead of killing the process, so that
/// loops can finish their files; Interrupted() reads it.
void InstallInterruptHandler();
bool Interrupted();

}  // namespace agrl::media
