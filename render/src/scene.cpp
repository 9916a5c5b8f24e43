#include "graspscope/render/scene.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "graspscope/core/error.hpp"

namespace graspscope::render {

RigidTransform top_down_camera(double height) {
  return look_at(Eigen::Vector3d(0, 0, height), Eigen::Vector3d::Zero());
}

double scene_reach(const Scene& scene, bool table, const ViewsphereRanges* views) {
  double objects = 0.0;
  for (const auto& object : scene.objects) {
    const auto box = bounding_box(transformed(*object.mesh, object.pose));
    objects = std::max({objects, box.min().cwiseAbs().maxCoeff(), box.max().cwiseAbs().maxCoeff()});
  }
  const double camera =
      views != nullptr ? objects + views->max_radius +
                             std::hypot(std::max(std::abs(views->min_x), std::abs(views->max_x)),
                                        std::max(std::abs(views->min_y), std::abs(views->max_y)))
                       : scene.camera_pose.translation.cwiseAbs().maxCoeff();
  const double plane = scene.table.enabled && table ? scene.table.half_size : 0.0;
  return std::max({objects, camera, plane});
}

void check_octree_resolution(double resolution, double reach) {
  if (!(resolution > 0) || reach >= 32767.0 * resolution)
    throw Error("--octree-resolution " + std::to_string(resolution) +
                " m is too fine for a scene reaching " + std::to_string(reach) +
                " m from the origin (OctoMap spans 32767 leaves each way; use at least " +
                std::to_string(reach / 32767.0) + " m)");
}

}  // namespace graspscope::render
