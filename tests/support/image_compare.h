#pragma once
// Golden-image comparison in the style of Magnum's CompareImage: fails on
// the maximum and the mean per-channel delta, says where the images differ,
// writes the actual image and a diff beside the build, and regenerates the
// golden file when AGRL_UPDATE_GOLDEN=1.

#include <string>

#include "render/renderer.h"

namespace agrl::testing {

struct ImageDelta {
  int max = 0;      ///< largest per-channel difference (0..255)
  double mean = 0;  ///< mean per-channel difference
  int worst_x = -1, worst_y = -1;
};

ImageDelta Compare(const render::Image& a, const render::Image& b);

/// Compares `actual` with tests/task/golden_frames/NAME; empty string when within
/// both thresholds, else a message (and actual + diff PNGs in /tmp).
std::string CompareWithGolden(const render::Image& actual, const std::string& name, int max_delta,
                              double mean_delta);

}  // namespace agrl::testing
