#pragma once
// The video and image codecs (OpenCV's videoio and imgcodecs, and through
// them FFmpeg, GStreamer and 150 more libraries) live in a plugin,
// libagrl_codecs.so, that media loads the first time a video or an image
// is written or read: a command that writes neither starts without them
// (about 155 ms and 120 MB less per process). Frames cross as BGR bytes,
// 3 per pixel, rows packed.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace agrl::media::internal {

/// The plugin's entry points (media/codecs_plugin.cc). The plugin is built
/// from the same tree with the same compiler and flags: C++ types cross.
struct Codecs {
  int version;  ///< kCodecsVersion of the plugin's build
  /// An H.264 (avc1) writer for `path` through FFmpeg; nullptr when it
  /// cannot open (errno: the encoder's reason, 0 for no encoder).
  void* (*open_video)(const std::string& path, double fps, int width, int height);
  /// Appends a BGR frame of the writer's size.
  void (*write_video)(void* writer, const uint8_t* bgr, int width, int height);
  /// Flushes and closes (errno: the last write's error, if any).
  void (*close_video)(void* writer);
  /// The last frame of a video, BGR; false when it cannot be read.
  bool (*last_frame)(const std::string& path, std::vector<uint8_t>* bgr, int* width, int* height);
  /// `bgr` encoded as ".png" (`level`: zlib compression 0-9, -1 default) or
  /// ".jpg" (`level`: quality 0-100); false on failure.
  bool (*encode)(const char* ext, const uint8_t* bgr, int width, int height, int level,
                 std::vector<uint8_t>* out);
  /// An image file decoded to BGR; false when it cannot be read.
  bool (*read_image)(const std::string& path, std::vector<uint8_t>* bgr, int* width, int* height);
};

inline constexpr int kCodecsVersion = 1;

/// The plugin, loaded once: from $AGRL_CODECS when set, else from
/// lib/agrl/libagrl_codecs.so under the nearest of the four directories
/// above the executable (or the shared object, as the Python module) that
/// holds media. MediaError saying where it looked, and why, when it fails.
const Codecs& LoadCodecs();

}  // namespace agrl::media::internal
