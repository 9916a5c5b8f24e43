#include "graspscope/render/depth_inpaint.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include "graspscope/core/error.hpp"

namespace graspscope::render {

std::size_t count_no_return(const cv::Mat& depth) {
  GS_CHECK(depth.type() == CV_32FC1, "depth is float32");
  cv::Mat returns = depth > 0;  // false for NaN too
  return depth.total() - static_cast<std::size_t>(cv::countNonZero(returns));
}

cv::Mat inpaint_depth(const cv::Mat& depth) {
  GS_CHECK(depth.type() == CV_32FC1, "depth is float32");
  const cv::Mat holes = ~(depth > 0);
  if (cv::countNonZero(holes) == 0 || cv::countNonZero(holes) == static_cast<int>(depth.total()))
    return depth.clone();
  cv::Mat clean = depth.clone();
  clean.setTo(0.0f, holes);  // NaN out, so that resizing cannot spread it
  // Half resolution: inpainting's cost grows with the holes' area, and a sensor's holes are
  // large; the pixels that have a return are put back at full resolution below.
  cv::Mat small, small_holes, small_filled, filled;
  cv::resize(clean, small, cv::Size(), 0.5, 0.5, cv::INTER_NEAREST);
  cv::resize(holes, small_holes, small.size(), 0, 0, cv::INTER_NEAREST);
  cv::inpaint(small, small_holes, small_filled, 3, cv::INPAINT_TELEA);
  cv::resize(small_filled, filled, depth.size(), 0, 0, cv::INTER_LINEAR);
  clean.copyTo(filled, ~holes);
  return filled;
}

}  // namespace graspscope::render
