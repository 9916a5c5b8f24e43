#include "gl_projection.hpp"

#include <algorithm>
#include <limits>

namespace graspscope::render {

Eigen::Matrix4f projection_from_intrinsics(const CameraIntrinsics& k, double near, double far) {
  const double w = k.width, h = k.height;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 2 * k.fx / w;
  p(0, 1) = 2 * k.skew / w;
  p(0, 2) = (2 * k.cx + 1) / w - 1;
  // GL's window rows run bottom-up; mapping image row v to window row v makes glReadPixels return
  // the image top row first, so no flip is needed after reading back.
  p(1, 1) = 2 * k.fy / h;
  p(1, 2) = (2 * k.cy + 1) / h - 1;
  p(2, 2) = (far + near) / (far - near);
  p(2, 3) = -2 * far * near / (far - near);
  p(3, 2) = 1;
  return p.cast<float>();
}

std::pair<double, double> clip_range(const Scene& scene, const Eigen::Isometry3d& world_to_camera,
                                     bool with_table) {
  double nearest = std::numeric_limits<double>::infinity();
  double farthest = 0.0;
  auto include = [&](const Eigen::Vector3d& world_point, double radius) {
    const double z = (world_to_camera * world_point).z();
    nearest = std::min(nearest, z - radius);
    farthest = std::max(farthest, z + radius);
  };
  for (const auto& object : scene.objects) {
    const Eigen::AlignedBox3d box = bounding_box(*object.mesh);
    include(object.pose * box.center(), box.sizes().norm() / 2);
  }
  if (with_table) {
    const double s = scene.table.half_size;
    for (const auto& corner : {Eigen::Vector3d(-s, -s, 0), Eigen::Vector3d(s, -s, 0),
                               Eigen::Vector3d(s, s, 0), Eigen::Vector3d(-s, s, 0)}) {
      include(corner, 0.0);
    }
  }
  if (!(farthest > 0)) return {0.01, 10.0};  // nothing in front of the camera
  const double near = std::max(nearest * 0.9, 1e-3);
  return {near, std::max(farthest * 1.1, near * 2)};
}

}  // namespace graspscope::render
