// Centre-and-align crops, the network input of the Dex-Net 2.0 / GQ-CNN family: the depth image
// moved so the grasp centre is the crop centre and turned so the jaw axis runs along the crop's
// +x, 96 x 96 pixels brought to 32 x 32. Each crop keeps its affine map back to the image.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/grasp2d.hpp"

namespace graspscope::sessions {

enum class CropMode {
  kDataset,  // Dex-Net dataset generation: rotate and crop 96 x 96 at full resolution, then resize
  kPolicy,   // gqcnn's policy: resize the whole image by 32 / 96 first, then rotate and crop
};

struct CropOptions {
  int crop_size = 96;    // pixels, at full resolution
  int output_size = 32;  // pixels of the network input
  CropMode mode = CropMode::kDataset;
};

struct GRASPSCOPE_SESSIONS_API CropTransform {
  // Crop pixel (x, y) -> image pixel (x, y), and back.
  Eigen::Matrix<double, 2, 3> crop_to_image;
  Eigen::Matrix<double, 2, 3> image_to_crop;
  Eigen::Vector2d to_image(const Eigen::Vector2d& crop_pixel) const;
  Eigen::Vector2d to_crop(const Eigen::Vector2d& image_pixel) const;
};

struct GraspCrop {
  cv::Mat depth;  // output_size x output_size float32 metres (bilinear; 0 outside the image)
  cv::Mat mask;   // the same size, the image's mask type (nearest), when a mask was given
  CropTransform transform;
};

GRASPSCOPE_SESSIONS_API GraspCrop crop_grasp(const cv::Mat& depth, const Grasp2D& grasp,
                                             const CropOptions& options = {},
                                             const cv::Mat& mask = cv::Mat());

}  // namespace graspscope::sessions
