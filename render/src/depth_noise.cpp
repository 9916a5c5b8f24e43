#include "graspscope/render/depth_noise.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "graspscope/core/error.hpp"

namespace graspscope::render {

void DepthNoise::validate(const std::string& source) const {
  auto require = [&](bool ok, const char* what) {
    if (!ok) throw Error(source + ": " + what);
  };
  require(std::isfinite(gamma_shape) && gamma_shape > 0, "noise gamma shape must be positive");
  require(std::isfinite(gamma_scale) && gamma_scale > 0, "noise gamma scale must be positive");
  require(std::isfinite(gp_sigma) && gp_sigma >= 0, "noise GP sigma must be >= 0 metres");
  require(std::isfinite(gp_rescale) && gp_rescale >= 1, "noise GP rescale must be >= 1");
  require(gp_probability >= 0 && gp_probability <= 1, "noise GP probability must be in [0, 1]");
}

DepthNoiseApplied apply_depth_noise(cv::Mat& depth, const DepthNoise& noise, RandomStream& random) {
  GS_CHECK(depth.type() == CV_32FC1, "depth must be float32");
  DepthNoiseApplied applied;
  applied.gamma_factor = random.gamma(noise.gamma_shape, noise.gamma_scale);
  applied.gp_applied = random.uniform(0.0, 1.0) < noise.gp_probability;
  cv::Mat gp;
  if (applied.gp_applied) {
    const int rows = std::max(1, static_cast<int>(depth.rows / noise.gp_rescale));
    const int cols = std::max(1, static_cast<int>(depth.cols / noise.gp_rescale));
    cv::Mat coarse(rows, cols, CV_32FC1);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c)
        coarse.at<float>(r, c) = static_cast<float>(random.normal(0.0, noise.gp_sigma));
    }
    cv::resize(coarse, gp, depth.size(), 0, 0, cv::INTER_CUBIC);
  }
  for (int r = 0; r < depth.rows; ++r) {
    float* row = depth.ptr<float>(r);
    const float* gp_row = applied.gp_applied ? gp.ptr<float>(r) : nullptr;
    for (int c = 0; c < depth.cols; ++c) {
      if (!(row[c] > 0)) continue;
      row[c] = static_cast<float>(row[c] * applied.gamma_factor) + (gp_row ? gp_row[c] : 0.f);
    }
  }
  return applied;
}

}  // namespace graspscope::render
