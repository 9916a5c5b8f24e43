#include "graspscope/render/flying_pixels.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "graspscope/core/error.hpp"

namespace graspscope::render {

std::size_t remove_flying_pixels(cv::Mat& depth, double step) {
  if (!(step > 0) || !std::isfinite(step)) {
    throw Error("flying-pixel step must be a positive share of the depth, got " +
                std::to_string(step));
  }
  GS_CHECK(depth.type() == CV_32FC1, "depth must be float32");
  const cv::Mat input = depth.clone();
  const auto at = [&](int r, int c) {
    return r < 0 || c < 0 || r >= input.rows || c >= input.cols ? 0.0f : input.at<float>(r, c);
  };
  // (row, column) offsets of one neighbour on the row, the column and the two diagonals; the
  // other neighbour lies opposite.
  constexpr int kLines[4][2] = {{0, 1}, {1, 0}, {1, 1}, {1, -1}};
  const float share = static_cast<float>(step);
  std::size_t removed = 0;
  for (int r = 0; r < input.rows; ++r) {
    const float* row = input.ptr<float>(r);
    for (int c = 0; c < input.cols; ++c) {
      const float z = row[c];
      if (!(z > 0)) continue;
      const float jump = share * z;
      for (const auto& line : kLines) {
        const float a = at(r - line[0], c - line[1]);
        const float b = at(r + line[0], c + line[1]);
        if (!(a > 0 && b > 0)) continue;
        if (std::min(a, b) + jump < z && z + jump < std::max(a, b)) {
          depth.at<float>(r, c) = 0.0f;
          ++removed;
          break;
        }
      }
    }
  }
  return removed;
}

}  // namespace graspscope::render
