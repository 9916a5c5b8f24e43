// Rigid transforms with named frames, as autolab_core's RigidTransform: T maps points in
// from_frame to to_frame (a camera pose is T_camera_world: from "camera" to "world").
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <string>

#include "graspscope/render/export.hpp"

namespace graspscope::render {

struct GRASPSCOPE_RENDER_API RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // metres
  std::string from_frame = "camera";
  std::string to_frame = "world";

  Eigen::Isometry3d isometry() const;
  RigidTransform inverse() const;
  Eigen::Vector3d apply(const Eigen::Vector3d& point) const {
    return rotation * point + translation;
  }
};

// The camera at eye looking at target, camera y pointing as close to -up as possible (image rows
// run "down" the world); from "camera" to "world".
GRASPSCOPE_RENDER_API RigidTransform look_at(const Eigen::Vector3d& eye,
                                             const Eigen::Vector3d& target,
                                             const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

// autolab_core .tf text: from_frame, to_frame, translation, then the rotation's three rows.
GRASPSCOPE_RENDER_API RigidTransform read_transform(const std::filesystem::path& path);
GRASPSCOPE_RENDER_API void write_transform(const RigidTransform& transform,
                                           const std::filesystem::path& path);

}  // namespace graspscope::render
