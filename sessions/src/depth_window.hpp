// Depth at a grasp centre, as the samplers read it: the nearest return in a small window, on the
// object mask when there is one.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

// True where mask (uint8 or uint16) is non-zero, or everywhere when mask is empty.
bool on_mask(const cv::Mat& mask, int row, int col);

// The nearest positive depth in the (2 half + 1)-wide window at pixel (x, y), only where the mask
// is non-zero; 0 when there is none. depth: H x W float32 metres.
GRASPSCOPE_SESSIONS_INTERNAL double nearest_depth(const cv::Mat& depth,
                                                  const Eigen::Vector2d& pixel, int half,
                                                  const cv::Mat& mask = cv::Mat());

}  // namespace graspscope::sessions
