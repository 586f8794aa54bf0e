#include "tests/support/image_compare.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "media/media.h"
#include "tests/support/run.h"

namespace agrl::testing {

ImageDelta Compare(const render::Image& a, const render::Image& b) {
  ImageDelta d;
  if (a.width != b.width || a.height != b.height) {
    d.max = 255;
    d.mean = 255;
    return d;
  }
  double sum = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width * 3; ++x) {
      int v = std::abs(static_cast<int>(a.row(y)[x]) - static_cast<int>(b.row(y)[x]));
      sum += v;
      if (v > d.max) d.max = v, d.worst_x = x / 3, d.worst_y = y;
    }
  d.mean = sum / (static_cast<double>(a.width) * a.height * 3);
  return d;
}

std::string CompareWithGolden(const render::Image& actual, const std::string& name, int max_delta,
                              double mean_delta) {
  std::string golden = SourceDir() + "/tests/task/golden_frames/" + name;
  const char* update = std::getenv("AGRL_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    media::WritePng(golden, actual);
    return "";
  }
  render::Image expected = media::ReadPng(golden);
  if (expected.width == 0)
    return golden + " is missing (run with AGRL_UPDATE_GOLDEN=1 to create it)";
  ImageDelta d = Compare(actual, expected);
  if (d.max <= max_delta && d.mean <= mean_delta) return "";
  std::string stem = "/tmp/agrl_golden_" + name;
  media::WritePng(stem + ".actual.png", actual);
  if (actual.width == expected.width && actual.height == expected.height) {
    render::Image diff = actual;
    for (size_t i = 0; i < diff.rgb.size(); ++i)
      diff.rgb[i] = static_cast<uint8_t>(std::min(
          255, 4 * std::abs(static_cast<int>(actual.rgb[i]) - static_cast<int>(expected.rgb[i]))));
    media::WritePng(stem + ".diff.png", diff);
  }
  return name + ": max delta " + std::to_string(d.max) + " (allowed " + std::to_string(max_delta) +
         ") at (" + std::to_string(d.worst_x) + ", " + std::to_string(d.worst_y) + "), mean " +
         std::to_string(d.mean) + " (allowed " + std::to_string(mean_delta) + "); wrote " + stem +
         ".actual.png and .diff.png";
}

}  // namespace agrl::testing
