// A scene: a table plane (z = 0, world frame, z up), objects (a mesh and its pose) and a camera
// (intrinsics and pose T_camera_world).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/render/export.hpp"
#include "graspscope/render/rigid_transform.hpp"
#include "graspscope/render/triangle_mesh.hpp"
#include "graspscope/render/viewsphere.hpp"

namespace graspscope::render {

struct SceneObject {
  std::string name;
  std::shared_ptr<const TriangleMesh> mesh;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // object -> world
  std::uint16_t id = 1;                                    // segmentation id, >= 1
};

struct Table {
  bool enabled = true;
  double half_size = 2.0;  // metres: the table is a square of side 2 * half_size on z = 0
};

struct Scene {
  std::vector<SceneObject> objects;
  Table table;
  CameraIntrinsics intrinsics;
  RigidTransform camera_pose;  // camera -> world
};

// A camera at height metres above the origin looking straight down, image x along world +x and
// image y along world -y.
GRASPSCOPE_RENDER_API RigidTransform top_down_camera(double height);

// How far from the world origin the table (when `table`), the objects and the camera (or, with
// view ranges, any viewsphere camera about the objects) reach, along any axis; metres.
GRASPSCOPE_RENDER_API double scene_reach(const Scene& scene, bool table,
                                         const ViewsphereRanges* views = nullptr);

// Error (naming --octree-resolution) when an OctoMap of leaves of `resolution` metres cannot
// reach every point within `reach` metres of the origin: its 16-bit keys span 32767 leaves each
// way.
GRASPSCOPE_RENDER_API void check_octree_resolution(double resolution, double reach);

}  // namespace graspscope::render
