#include "graspscope/render/flying_pixels.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "graspscope/core/error.hpp"

namespace graspscope::render {
namespace {

constexpr float kNear = 0.5f, kFar = 0.7f;

TEST(FlyingPixels, StepEdgeLosesItsMixedPixelsAndKeepsBothPlanes) {
  // Two noisy planes (sigma 1 mm) meeting at a vertical edge, with two columns of mixed pixels
  // interpolated a third and two thirds of the way from the near depth to the far one.
  cv::Mat depth(48, 64, CV_32FC1);
  cv::randn(depth, 0.0, 0.001);
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) {
      float& z = depth.at<float>(r, c);
      z = c < 30 ? kNear + z : c > 31 ? kFar + z : kNear + (kFar - kNear) * (c - 29) / 3.0f;
    }
  }
  const cv::Mat input = depth.clone();
  EXPECT_EQ(remove_flying_pixels(depth), 2u * depth.rows);
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) {
      const bool mixed = c == 30 || c == 31;
      EXPECT_EQ(depth.at<float>(r, c), mixed ? 0.0f : input.at<float>(r, c)) << r << ", " << c;
    }
  }
}

TEST(FlyingPixels, DiscEdgeLosesThePixelsBetweenTheSurfaces) {
  // A near disc over a far plane; each pixel's depth is the two depths weighted by how much of
  // the pixel the disc covers (8 x 8 samples), as a sensor pixel averages what it sees.
  cv::Mat depth(48, 64, CV_32FC1), coverage(48, 64, CV_32FC1);
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) {
      int inside = 0;
      for (int i = 0; i < 8; ++i) {
        for (int j = 0; j < 8; ++j) {
          const double x = c + (j + 0.5) / 8 - 32.4, y = r + (i + 0.5) / 8 - 24.7;
          inside += x * x + y * y < 12.3 * 12.3;
        }
      }
      coverage.at<float>(r, c) = inside / 64.0f;
      depth.at<float>(r, c) = kFar + (kNear - kFar) * coverage.at<float>(r, c);
    }
  }
  const cv::Mat input = depth.clone();
  const std::size_t removed = remove_flying_pixels(depth);
  std::size_t floating = 0;
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) {
      const float z = input.at<float>(r, c), share = coverage.at<float>(r, c);
      if (share == 0.0f || share == 1.0f) {
        EXPECT_EQ(depth.at<float>(r, c), z) << "plane pixel " << r << ", " << c;
      } else if (std::abs(z - kNear) > kFlyingPixelStep * z &&
                 std::abs(z - kFar) > kFlyingPixelStep * z) {
        ++floating;  // farther from both surfaces than a step: in free space
        EXPECT_EQ(depth.at<float>(r, c), 0.0f) << "mixed pixel " << r << ", " << c;
      }
    }
  }
  EXPECT_GT(floating, 40u);
  EXPECT_GE(removed, floating);
}

TEST(FlyingPixels, SlopesAndThinObjectsStay) {
  // A plane whose depth grows 1 % a pixel (79 degrees from face-on at f = 525 px), crossed by a
  // one-pixel wire in front of it and with a hole (no return) in it.
  cv::Mat depth(32, 32, CV_32FC1);
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) depth.at<float>(r, c) = 0.5f * std::pow(1.01f, c);
  }
  depth.col(16).setTo(0.3f);
  depth.at<float>(8, 8) = 0.0f;
  const cv::Mat input = depth.clone();
  EXPECT_EQ(remove_flying_pixels(depth), 0u);
  EXPECT_EQ(cv::norm(depth, input, cv::NORM_INF), 0.0);
}

TEST(FlyingPixels, StepMustBePositive) {
  cv::Mat depth(4, 4, CV_32FC1, cv::Scalar(0.5));
  EXPECT_THROW(remove_flying_pixels(depth, 0.0), Error);
  EXPECT_THROW(remove_flying_pixels(depth, -0.1), Error);
  EXPECT_THROW(remove_flying_pixels(depth, std::nan("")), Error);
}

}  // namespace
}  // namespace graspscope::render
