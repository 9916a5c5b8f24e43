#include "graspscope/render/viewsphere.hpp"

#include <cmath>

#include "graspscope/core/error.hpp"

namespace graspscope::render {

void ViewsphereRanges::validate(const std::string& source) const {
  auto range = [&](const char* name, double lo, double hi) {
    if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi)
      throw Error(source + ": " + name + " range [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "] is empty or not finite");
  };
  range("radius", min_radius, max_radius);
  range("elevation", min_elevation, max_elevation);
  range("azimuth", min_azimuth, max_azimuth);
  range("roll", min_roll, max_roll);
  range("x", min_x, max_x);
  range("y", min_y, max_y);
  if (min_radius <= 0) throw Error(source + ": radius must be positive metres");
  if (min_elevation < 0 || max_elevation >= M_PI / 2)
    throw Error(source + ": elevation must lie in [0, 90) degrees from the table normal");
}

RigidTransform viewsphere_pose(double radius, double elevation, double azimuth, double roll,
                               double x, double y, const Eigen::Vector2d& object_xy) {
  const Eigen::Vector3d on_sphere(radius * std::cos(azimuth) * std::sin(elevation),
                                  radius * std::sin(azimuth) * std::sin(elevation),
                                  radius * std::cos(elevation));
  const Eigen::Vector3d z = -on_sphere.normalized();
  Eigen::Vector3d cam_x(z.y(), -z.x(), 0.0);
  cam_x = cam_x.norm() < 1e-12 ? Eigen::Vector3d::UnitX() : cam_x.normalized();
  Eigen::Vector3d cam_y = z.cross(cam_x).normalized();
  if (cam_y.z() > 0) {  // keep image rows running down the world
    cam_x = -cam_x;
    cam_y = z.cross(cam_x).normalized();
  }
  Eigen::Matrix3d rotation;
  rotation << cam_x, cam_y, z;
  RigidTransform pose;
  pose.rotation = Eigen::AngleAxisd(roll, z).toRotationMatrix() * rotation;
  pose.translation = on_sphere + Eigen::Vector3d(x + object_xy.x(), y + object_xy.y(), 0.0);
  return pose;
}

ViewSample sample_view(const ViewsphereRanges& r, const Eigen::Vector2d& object_xy,
                       RandomStream& random) {
  ViewSample s;
  s.radius = random.uniform(r.min_radius, r.max_radius);
  s.elevation = random.uniform(r.min_elevation, r.max_elevation);
  s.azimuth = random.uniform(r.min_azimuth, r.max_azimuth);
  s.roll = random.uniform(r.min_roll, r.max_roll);
  s.x = random.uniform(r.min_x, r.max_x);
  s.y = random.uniform(r.min_y, r.max_y);
  s.camera_pose = viewsphere_pose(s.radius, s.elevation, s.azimuth, s.roll, s.x, s.y, object_xy);
  return s;
}

}  // namespace graspscope::render
