#include "graspscope/render/depth_noise.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "graspscope/core/error.hpp"

namespace graspscope::render {
namespace {

cv::Mat flat_depth() {
  cv::Mat depth(120, 160, CV_32FC1, cv::Scalar(0.7));
  depth(cv::Rect(0, 0, 20, 20)).setTo(0.0f);  // a hole: no return
  return depth;
}

TEST(DepthNoise, GammaFactorMultipliesEveryReturnAndHolesStay) {
  DepthNoise noise;
  noise.gp_probability = 0.0;
  double sum = 0, sum_sq = 0;
  const int images = 400;
  for (int seed = 0; seed < images; ++seed) {
    cv::Mat depth = flat_depth();
    RandomStream random(seed);
    const DepthNoiseApplied applied = apply_depth_noise(depth, noise, random);
    EXPECT_FALSE(applied.gp_applied);
    EXPECT_EQ(depth.at<float>(5, 5), 0.0f);
    EXPECT_NEAR(depth.at<float>(60, 80), 0.7 * applied.gamma_factor, 1e-6);
    EXPECT_NEAR(depth.at<float>(119, 159), 0.7 * applied.gamma_factor, 1e-6);
    sum += applied.gamma_factor;
    sum_sq += applied.gamma_factor * applied.gamma_factor;
  }
  const double mean = sum / images, sd = std::sqrt(sum_sq / images - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.005);
  EXPECT_NEAR(sd, std::sqrt(1000.0) * 0.001, 0.004);  // Gamma(k, theta): sd = sqrt(k) theta
}

TEST(DepthNoise, GaussianProcessNoiseIsSmoothAndScaled) {
  DepthNoise noise;
  noise.gp_probability = 1.0;
  noise.gamma_shape = 1e9;  // factor ~ 1 exactly
  noise.gamma_scale = 1e-9;
  cv::Mat depth = flat_depth();
  RandomStream random(3);
  ASSERT_TRUE(apply_depth_noise(depth, noise, random).gp_applied);
  EXPECT_EQ(depth.at<float>(5, 5), 0.0f);
  double sum_sq = 0, neighbour = 0;
  int n = 0;
  for (int r = 20; r < depth.rows; ++r) {
    for (int c = 20; c + 1 < depth.cols; ++c) {
      const double e = depth.at<float>(r, c) - 0.7, e_next = depth.at<float>(r, c + 1) - 0.7;
      sum_sq += e * e;
      neighbour += e * e_next;
      ++n;
    }
  }
  const double sd = std::sqrt(sum_sq / n);
  // Bicubic upsampling of i.i.d. N(0, 0.005^2) keeps the grid values and smooths between them.
  EXPECT_GT(sd, 0.003);
  EXPECT_LT(sd, 0.0055);
  EXPECT_GT(neighbour / sum_sq, 0.8) << "neighbouring pixels must be correlated";
}

TEST(DepthNoise, SameSeedSameNoise) {
  cv::Mat a = flat_depth(), b = flat_depth(), c = flat_depth();
  RandomStream ra(9), rb(9), rc(10);
  const DepthNoise noise;
  apply_depth_noise(a, noise, ra);
  apply_depth_noise(b, noise, rb);
  apply_depth_noise(c, noise, rc);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
}

TEST(DepthNoise, BadParametersAreErrors) {
  DepthNoise noise;
  noise.gp_probability = 1.5;
  EXPECT_THROW(noise.validate("noise"), Error);
  noise = DepthNoise{};
  noise.gamma_shape = 0;
  EXPECT_THROW(noise.validate("noise"), Error);
}

}  // namespace
}  // namespace graspscope::render
