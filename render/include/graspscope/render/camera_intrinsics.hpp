// Pinhole camera intrinsics K = [[fx, skew, cx], [0, fy, cy], [0, 0, 1]] with the image size
// (thesis eq. 3.1), in autolab_core's conventions: pixel (x, y) = column, row; x right, y down;
// the centre of pixel (0, 0) is at (0, 0); camera frame x right, y down, z along the optical axis.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "graspscope/render/export.hpp"

namespace graspscope::render {

struct GRASPSCOPE_RENDER_API CameraIntrinsics {
  std::string frame = "camera";
  double fx = 525.0;  // pixels
  double fy = 525.0;
  double cx = 319.5;
  double cy = 239.5;
  double skew = 0.0;
  int width = 640;
  int height = 480;

  Eigen::Matrix3d K() const;
  // Camera-frame point (metres, z > 0) -> pixel (x, y).
  Eigen::Vector2d project(const Eigen::Vector3d& point) const;
  // Pixel (x, y) and depth z (metres) -> camera-frame point.
  Eigen::Vector3d deproject(const Eigen::Vector2d& pixel, double depth) const;
  // Error naming source when a value is non-finite or out of range.
  void validate(const std::string& source) const;
};

// gqcnn's Primesense default: 640 x 480, fx = fy = 525, cx = 319.5, cy = 239.5.
GRASPSCOPE_RENDER_API CameraIntrinsics primesense_intrinsics();

// autolab_core .intr JSON: {"_fx", "_fy", "_cx", "_cy", "_skew", "_height", "_width", "_frame",
// "_K"}.
GRASPSCOPE_RENDER_API CameraIntrinsics read_intrinsics(const std::filesystem::path& path);
// The same object inside another file; source names where it is in errors.
GRASPSCOPE_RENDER_API CameraIntrinsics intrinsics_from_json(const nlohmann::json& j,
                                                            const std::string& source);
GRASPSCOPE_RENDER_API nlohmann::json intrinsics_json(const CameraIntrinsics& intrinsics);
GRASPSCOPE_RENDER_API void write_intrinsics(const CameraIntrinsics& intrinsics,
                                            const std::filesystem::path& path);

}  // namespace graspscope::render
