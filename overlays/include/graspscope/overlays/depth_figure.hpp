// A depth image as a figure: colour-mapped (gray_r by default), "no return" pixels in their own
// colour, a colour bar in metres beside it; drawn with cairo in DejaVu Sans, written as PNG.
#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>

#include "graspscope/overlays/export.hpp"

namespace graspscope::overlays {

struct DepthFigureOptions {
  std::string colormap = "gray_r";
  std::optional<double> min_depth, max_depth;  // metres; default: the range of valid pixels
};

// depth: H x W float32 metres; 0 or NaN = no return. Written atomically.
GRASPSCOPE_OVERLAYS_API void write_depth_figure(const cv::Mat& depth,
                                                const std::filesystem::path& png,
                                                const DepthFigureOptions& options = {});

}  // namespace graspscope::overlays
