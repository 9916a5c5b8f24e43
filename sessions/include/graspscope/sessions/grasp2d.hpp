// A parallel-jaw grasp in the image (gqcnn's Grasp2D): centre in pixels, jaw-axis angle, depth of
// the centre along the optical axis, and opening width. Angles: the jaw axis from image +x towards
// +y (x right, y down), radians. Conversions to the CEM's 5-D feature, 3-D gripper poses, and
// Dex-Net hand_poses rows.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>

#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/render/rigid_transform.hpp"
#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

struct GRASPSCOPE_SESSIONS_API Grasp2D {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // pixels (x, y), sub-pixel
  double angle = 0.0;                                // radians, jaw axis from +x towards +y
  double depth = 0.0;                                // metres, camera z of the grasp centre
  double width = 0.05;                               // metres, gripper opening
  // The contact pixels a sampler found (x, y), when it found them.
  std::optional<std::array<Eigen::Vector2d, 2>> contacts;

  Eigen::Vector2d axis() const;  // unit jaw axis in the image
  // The opening in pixels at the grasp depth: the projected distance between two camera-frame
  // points width apart at that depth (gqcnn's width_px).
  double width_px(const render::CameraIntrinsics& k) const;
  // The jaw centres in the image: center -/+ width_px / 2 along the axis.
  std::array<Eigen::Vector2d, 2> endpoints(const render::CameraIntrinsics& k) const;

  // The CEM feature [p1x, p1y, p2x, p2y, depth] (thesis 5.1.1) and back; the opening stays the
  // gripper's (as gqcnn's from_feature_vec), the jaw pixels fix the centre and the angle.
  Eigen::Matrix<double, 5, 1> feature(const render::CameraIntrinsics& k) const;
  static Grasp2D from_feature(const Eigen::Matrix<double, 5, 1>& feature, double width);

  // Gripper pose T_grasp_camera (gqcnn's convention): x = approach (the optical axis), y = jaw
  // axis, z = x cross y; origin at the deprojected centre.
  render::RigidTransform pose_in_camera(const render::CameraIntrinsics& k) const;
  render::RigidTransform pose_in_world(const render::CameraIntrinsics& k,
                                       const render::RigidTransform& camera_pose) const;

  // Dex-Net hand_poses row: [row, col, depth, angle in [0, 2 pi), row - cy, col - cx, width_px].
  Eigen::Matrix<double, 7, 1> hand_pose(const render::CameraIntrinsics& k) const;
  static Grasp2D from_hand_pose(const Eigen::Matrix<double, 7, 1>& row,
                                const render::CameraIntrinsics& k);
};

}  // namespace graspscope::sessions
