// The pose and camera blocks that graspscope's JSON files share (grasps.json, results.json,
// scene.json, frames.json): a 4 x 4 rigid transform as rows, and the camera as
// {"intrinsics": autolab_core's .intr object, "pose_camera_to_world": rows}. One writer beside
// its reader.
#pragma once

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>

#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/render/export.hpp"
#include "graspscope/render/rigid_transform.hpp"

namespace graspscope::render {

GRASPSCOPE_RENDER_API nlohmann::json transform_json(const Eigen::Isometry3d& transform);
GRASPSCOPE_RENDER_API nlohmann::json transform_json(const RigidTransform& transform);
// Error naming source unless j is 4 x 4 rows of finite numbers whose rotation is proper; the
// frames are from_frame -> to_frame.
GRASPSCOPE_RENDER_API RigidTransform transform_from_json(const nlohmann::json& j,
                                                         const std::string& source,
                                                         const std::string& from_frame = "camera",
                                                         const std::string& to_frame = "world");

struct CameraView {
  CameraIntrinsics intrinsics;
  RigidTransform pose;  // camera -> world, from the intrinsics' frame
};

GRASPSCOPE_RENDER_API nlohmann::json camera_json(const CameraIntrinsics& intrinsics,
                                                 const RigidTransform& pose);
// Error naming source (and the key) when the block is missing a part or a part is malformed.
GRASPSCOPE_RENDER_API CameraView camera_from_json(const nlohmann::json& j,
                                                  const std::string& source);

}  // namespace graspscope::render
