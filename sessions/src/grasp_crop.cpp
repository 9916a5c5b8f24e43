#include "graspscope/sessions/grasp_crop.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {
namespace {

Eigen::Matrix<double, 2, 3> invert(const Eigen::Matrix<double, 2, 3>& m) {
  Eigen::Matrix3d full = Eigen::Matrix3d::Identity();
  full.topRows<2>() = m;
  return full.inverse().topRows<2>();
}

// Output pixel (u, v) -> source pixel: centre + scale * R(angle) * ((u, v) - output centre).
// A bilinear 96 -> 32 resize reads the aligned 96 x 96 crop at 3 (u - 15.5) from its centre, so
// this one warp is Dex-Net's rotate-crop-resize with one interpolation instead of two.
Eigen::Matrix<double, 2, 3> output_to_source(const Eigen::Vector2d& centre, double angle,
                                             double scale, int output_size) {
  const double c = std::cos(angle) * scale, s = std::sin(angle) * scale;
  const double half = (output_size - 1) / 2.0;
  Eigen::Matrix<double, 2, 3> m;
  m << c, -s, centre.x() - c * half + s * half, s, c, centre.y() - s * half - c * half;
  return m;
}

cv::Mat warp(const cv::Mat& source, const Eigen::Matrix<double, 2, 3>& output_to_source, int size,
             int interpolation) {
  cv::Mat m(2, 3, CV_64F);
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 3; ++c) m.at<double>(r, c) = output_to_source(r, c);
  }
  cv::Mat out;
  cv::warpAffine(source, out, m, cv::Size(size, size), interpolation | cv::WARP_INVERSE_MAP,
                 cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

}  // namespace

Eigen::Vector2d CropTransform::to_image(const Eigen::Vector2d& p) const {
  return crop_to_image.leftCols<2>() * p + crop_to_image.col(2);
}

Eigen::Vector2d CropTransform::to_crop(const Eigen::Vector2d& p) const {
  return image_to_crop.leftCols<2>() * p + image_to_crop.col(2);
}

GraspCrop crop_grasp(const cv::Mat& depth, const Grasp2D& grasp, const CropOptions& o,
                     const cv::Mat& mask) {
  GS_CHECK(depth.type() == CV_32FC1, "depth must be float32");
  GS_CHECK(o.crop_size > 0 && o.output_size > 0, "crop sizes must be positive");
  GS_CHECK(mask.empty() || mask.size() == depth.size(), "mask must match the depth image");
  const double scale = static_cast<double>(o.crop_size) / o.output_size;
  GraspCrop crop;
  if (o.mode == CropMode::kDataset) {
    const auto map = output_to_source(grasp.center, grasp.angle, scale, o.output_size);
    crop.depth = warp(depth, map, o.output_size, cv::INTER_LINEAR);
    if (!mask.empty()) crop.mask = warp(mask, map, o.output_size, cv::INTER_NEAREST);
    crop.transform.crop_to_image = map;
  } else {
    // Resize first (bilinear; small pixel x reads full pixel scale x + (scale - 1) / 2), then
    // rotate and crop in the small image.
    const cv::Size small_size(static_cast<int>(std::lround(depth.cols / scale)),
                              static_cast<int>(std::lround(depth.rows / scale)));
    cv::Mat small_depth;
    cv::resize(depth, small_depth, small_size, 0, 0, cv::INTER_LINEAR);
    const double sx = static_cast<double>(depth.cols) / small_size.width;
    const double sy = static_cast<double>(depth.rows) / small_size.height;
    const Eigen::Vector2d small_centre((grasp.center.x() + 0.5) / sx - 0.5,
                                       (grasp.center.y() + 0.5) / sy - 0.5);
    const auto small_map = output_to_source(small_centre, grasp.angle, 1.0, o.output_size);
    crop.depth = warp(small_depth, small_map, o.output_size, cv::INTER_LINEAR);
    if (!mask.empty()) {
      cv::Mat small_mask;
      cv::resize(mask, small_mask, small_size, 0, 0, cv::INTER_NEAREST);
      crop.mask = warp(small_mask, small_map, o.output_size, cv::INTER_NEAREST);
    }
    // Small pixel -> full pixel: x_full = sx (x_small + 0.5) - 0.5.
    Eigen::Matrix3d small_to_full = Eigen::Matrix3d::Identity();
    small_to_full(0, 0) = sx;
    small_to_full(1, 1) = sy;
    small_to_full(0, 2) = 0.5 * sx - 0.5;
    small_to_full(1, 2) = 0.5 * sy - 0.5;
    Eigen::Matrix3d crop_to_small = Eigen::Matrix3d::Identity();
    crop_to_small.topRows<2>() = small_map;
    crop.transform.crop_to_image = (small_to_full * crop_to_small).topRows<2>();
  }
  crop.transform.image_to_crop = invert(crop.transform.crop_to_image);
  return crop;
}

}  // namespace graspscope::sessions
