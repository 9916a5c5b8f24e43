// Scale bars for image panels: a bar of a round length in metres (1, 2 or 5 times a power of
// ten, about a fifth of the panel's width) labelled "2 cm", dark on a light plate in the panel's
// bottom-right corner, its length the camera's at the median depth of the returns shown.
#pragma once

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <optional>
#include <string>

#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/export.hpp"
#include "graspscope/render/camera_intrinsics.hpp"

namespace graspscope::overlays {

struct ScaleBar {
  double metres = 0;  // 1, 2 or 5 x 10^n
  std::string label;  // "5 mm", "2 cm", "1 m"
  Rect bar;           // canvas points: the bar itself, without its label and plate
};

// The median of the returns (finite depth > 0) in crop of depth (H x W float32 metres); empty
// when the crop holds none.
GRASPSCOPE_OVERLAYS_INTERNAL std::optional<double> median_return_depth(const cv::Mat& depth,
                                                                       const cv::Rect& crop);

// The round length whose bar, at points_per_metre, comes nearest 20% of width_pt (on a log
// scale), and its label.
GRASPSCOPE_OVERLAYS_INTERNAL ScaleBar round_scale_bar(double points_per_metre, double width_pt);

// Draws the bar in panel (canvas points), which shows crop of depth at scale points per image
// pixel, and returns where. A metre spans fx / median image pixels: the pinhole's fx * L / Z at
// Z the median depth of the returns in the crop (a bar for that depth; nearer and farther
// surfaces are larger and smaller). Nothing drawn (empty) without returns in the crop, or where
// the panel is too small to hold the bar and its label. The label is 8 pt, or font_pt when > 0.
GRASPSCOPE_OVERLAYS_INTERNAL std::optional<ScaleBar> draw_scale_bar(
    Canvas& canvas, const Rect& panel, const cv::Mat& depth, const cv::Rect& crop, double scale,
    const render::CameraIntrinsics& k, double font_pt = 0);

}  // namespace graspscope::overlays
