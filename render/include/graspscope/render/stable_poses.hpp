// Stable resting poses of a rigid object on a plane with their probabilities, by the convex-hull
// topple method (Dex-Net / meshpy; Moll and Erdmann): each hull face's prior is its solid angle
// seen from the centre of mass; a face whose COM projection falls outside it topples across the
// nearest edge; probabilities flow to the faces that hold.
#pragma once

#include <Eigen/Geometry>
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

// Sorted by probability, highest first; poses below min_probability are dropped (Dex-Net keeps
// p >= 0.01). The probabilities of all poses before the cut sum to 1.
GRASPSCOPE_RENDER_API std::vector<StablePose> stable_poses(const TriangleMesh& mesh,
                                                           const Eigen::Vector3d& center_of_mass,
                                                           double min_probability = 0.01);

}  // namespace graspscope::render
