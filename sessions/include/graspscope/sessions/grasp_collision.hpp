// Is a grasp in collision? The gripper sweeps three boxes as it is lowered along the approach
// (the optical axis) from the camera to the grasp depth, open to the grasp's width: each jaw down
// to the tips, and the palm across both jaws down to jaw_depth above the tips. The boxes are
// checked against an OctoMap built from the depth image (works for real images, no
// meshes needed) or exactly against the scene's meshes and the table plane.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <span>
#include <string>

#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/render/occupancy_map.hpp"
#include "graspscope/render/rigid_transform.hpp"
#include "graspscope/render/scene.hpp"
#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/grasp2d.hpp"
#include "graspscope/sessions/gripper.hpp"

namespace graspscope::sessions {

struct JawBox {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // box frame -> world, at its centre
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // metres
};

// The swept boxes in the world frame: [0], [1] the jaws (inner faces width / 2 either side of
// the centre along the jaw axis, jaw_width thick, jaw_length across, from the camera to the grasp
// depth) and [2] the palm (spanning both jaws, from the camera to jaw_depth above the tips).
GRASPSCOPE_SESSIONS_API std::array<JawBox, 3> swept_jaws(const Grasp2D& grasp,
                                                         const render::CameraIntrinsics& k,
                                                         const render::RigidTransform& camera_pose,
                                                         const Gripper& gripper);
// The same for a gripper pose in the world (grasp frame: x approach, y jaw axis, origin at the
// centre), swept over reach metres along the approach up to the centre.
GRASPSCOPE_SESSIONS_API std::array<JawBox, 3> swept_jaws(const Eigen::Isometry3d& grasp_in_world,
                                                         double reach, double width,
                                                         const Gripper& gripper);

enum class CollisionCheck { kOccupancy, kMesh };
// "occupancy", "mesh"
GRASPSCOPE_SESSIONS_API const char* collision_check_name(CollisionCheck check);

struct CollisionResult {
  bool in_collision = false;
  CollisionCheck check = CollisionCheck::kMesh;
  int jaw = -1;  // the first box found in collision (0, 1 jaws, 2 palm), -1 when free
};

// Against an occupancy map; space no ray crossed collides when unknown_occupied.
GRASPSCOPE_SESSIONS_API CollisionResult check_collision(const Grasp2D& grasp,
                                                        const render::CameraIntrinsics& k,
                                                        const render::RigidTransform& camera_pose,
                                                        const Gripper& gripper,
                                                        const render::OccupancyMap& occupancy,
                                                        bool unknown_occupied = false);
// Exact: every object's triangles (separating-axis test) and the table plane z = 0.
GRASPSCOPE_SESSIONS_API CollisionResult check_collision(const Grasp2D& grasp,
                                                        const render::Scene& scene,
                                                        const Gripper& gripper);
GRASPSCOPE_SESSIONS_API CollisionResult check_collision(const std::array<JawBox, 3>& jaws,
                                                        const render::Scene& scene);
// The same with each object's world-frame bounds given, in scene.objects' order (computed once
// by a caller that checks many grasps: the analytic scorer).
GRASPSCOPE_SESSIONS_API CollisionResult
check_collision(const std::array<JawBox, 3>& jaws, const render::Scene& scene,
                std::span<const Eigen::AlignedBox3d> object_bounds);

// Separating-axis test of a triangle (world frame) against a box.
GRASPSCOPE_SESSIONS_API bool triangle_intersects_box(const Eigen::Vector3d& a,
                                                     const Eigen::Vector3d& b,
                                                     const Eigen::Vector3d& c, const JawBox& box);

}  // namespace graspscope::sessions
