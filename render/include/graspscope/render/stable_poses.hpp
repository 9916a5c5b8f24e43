// Stable resting poses of a rigid object on a plane with their probabilities, by the convex-hull
// topple method (Dex-Net / meshpy; Moll and Erdmann): each hull face's prior is its solid angle
// seen from the centre of mass; a face whose COM projection falls outside it topples across the
// nearest edge; probabilities flow to the faces that hold.
#pragma once

#include <Eigen/Geometry>
#include <numbers>
#include <string>
#include <vector>

#include "graspscope/render/export.hpp"
#include "graspscope/render/triangle_mesh.hpp"

namespace graspscope::render {

struct StablePose {
  double probability = 0.0;
  // Mesh frame -> table frame: the resting face on z = 0 (table below, z up), the centre of mass
  // straight above the origin.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d face_normal = Eigen::Vector3d::Zero();  // outward, mesh frame
};

// Poses whose face normals are within this angle are one pose (0.5 degrees, radians). Files with
// faces that are not quite flat (Dex-Net's box.obj) give hull facets a few hundredths of a degree
// apart; 0.5 degrees tilts a 10 cm object's top by 0.9 mm, below the millimetre depth noise of the
// structured-light sensors Dex-Net models, and stays under the facet spacing of any tessellated
// cylinder with fewer than 720 sides.
inline constexpr double kStablePoseMergeAngle = 0.5 * std::numbers::pi / 180;

// Sorted by probability, highest first; poses within kStablePoseMergeAngle are merged first, their
// probabilities summed, the most probable one's pose kept; poses below min_probability are dropped
// (Dex-Net keeps p >= 0.01). The probabilities of all poses before the cut sum to 1.
GRASPSCOPE_RENDER_API std::vector<StablePose> stable_poses(const TriangleMesh& mesh,
                                                           const Eigen::Vector3d& center_of_mass,
                                                           double min_probability = 0.01);

// The key under which the stable poses of mesh may be kept and reused: 16 hex digits, the
// FNV-1a hash of its vertices and triangles as loaded and of the version of stable_poses()'s
// method (raised whenever the poses it gives change).
GRASPSCOPE_RENDER_API std::string stable_pose_key(const TriangleMesh& mesh);

// The mesh as modelled, set down on the table: not rotated, its lowest point on z = 0 and the
// centre of mass straight above the origin; probability 1, the one pose the user fixed. Costs a
// pass over the vertices, where stable_poses() needs the convex hull.
GRASPSCOPE_RENDER_API StablePose modelled_pose(const TriangleMesh& mesh,
                                               const Eigen::Vector3d& center_of_mass);

}  // namespace graspscope::render
