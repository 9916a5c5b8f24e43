// The OpenGL projection that reproduces a pinhole camera's K exactly (pixel centres at +0.5,
// image rows in read-back order), and clip planes fitted tightly around a scene.
#pragma once

#include <Eigen/Geometry>
#include <utility>

#include "graspscope/render/scene.hpp"

namespace graspscope::render {

// Maps camera-frame points (x right, y down, z forward) to clip space.
Eigen::Matrix4f projection_from_intrinsics(const CameraIntrinsics& intrinsics, double near,
                                           double far);

// Near and far distances enclosing every object (and the table, when drawn) seen by the camera.
std::pair<double, double> clip_range(const Scene& scene, const Eigen::Isometry3d& world_to_camera,
                                     bool with_table);

}  // namespace graspscope::render
