#include "depth_window.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace graspscope::sessions {

bool on_mask(const cv::Mat& mask, int row, int col) {
  if (mask.empty()) return true;
  return mask.depth() == CV_16U ? mask.at<std::uint16_t>(row, col) != 0
                                : mask.at<std::uint8_t>(row, col) != 0;
}

double nearest_depth(const cv::Mat& depth, const Eigen::Vector2d& pixel, int half,
                     const cv::Mat& mask) {
  const int cr = static_cast<int>(std::lround(pixel.y())),
            cc = static_cast<int>(std::lround(pixel.x()));
  double nearest = std::numeric_limits<double>::infinity();
  for (int r = std::max(cr - half, 0); r <= std::min(cr + half, depth.rows - 1); ++r) {
    for (int c = std::max(cc - half, 0); c <= std::min(cc + half, depth.cols - 1); ++c) {
      const float d = depth.at<float>(r, c);
      if (d > 0 && on_mask(mask, r, c)) nearest = std::min<double>(nearest, d);
    }
  }
  return std::isfinite(nearest) ? nearest : 0.0;
}

}  // namespace graspscope::sessions
