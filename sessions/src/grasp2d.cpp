#include "graspscope/sessions/grasp2d.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace graspscope::sessions {

Eigen::Vector2d Grasp2D::axis() const { return {std::cos(angle), std::sin(angle)}; }

double Grasp2D::width_px(const render::CameraIntrinsics& k) const {
  const Eigen::Vector2d a = k.project({0.0, 0.0, depth});
  const Eigen::Vector2d b = k.project({width, 0.0, depth});
  return (a - b).norm();
}

std::array<Eigen::Vector2d, 2> Grasp2D::endpoints(const render::CameraIntrinsics& k) const {
  const Eigen::Vector2d half = 0.5 * width_px(k) * axis();
  return {center - half, center + half};
}

Eigen::Matrix<double, 5, 1> Grasp2D::feature(const render::CameraIntrinsics& k) const {
  const auto [p1, p2] = endpoints(k);
  Eigen::Matrix<double, 5, 1> v;
  v << p1.x(), p1.y(), p2.x(), p2.y(), depth;
  return v;
}

Grasp2D Grasp2D::from_feature(const Eigen::Matrix<double, 5, 1>& v, double width) {
  const Eigen::Vector2d p1(v[0], v[1]), p2(v[2], v[3]);
  Grasp2D g;
  g.center = (p1 + p2) / 2;
  const Eigen::Vector2d d = p2 - p1;
  g.angle = d.norm() > 0 ? std::atan2(d.y(), d.x()) : 0.0;
  g.depth = v[4];
  g.width = width;
  return g;
}

render::RigidTransform Grasp2D::pose_in_camera(const render::CameraIntrinsics& k) const {
  // The jaw axis in the camera frame: the direction between the deprojected jaw centres, which
  // equals (cos, sin, 0) for a camera without skew and with fx = fy.
  const auto [p1, p2] = endpoints(k);
  const Eigen::Vector3d jaw = (k.deproject(p2, depth) - k.deproject(p1, depth)).normalized();
  const Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();
  render::RigidTransform pose;
  pose.rotation.col(0) = approach;
  pose.rotation.col(1) = jaw;
  pose.rotation.col(2) = approach.cross(jaw);
  pose.translation = k.deproject(center, depth);
  pose.from_frame = "grasp";
  pose.to_frame = k.frame;
  return pose;
}

render::RigidTransform Grasp2D::pose_in_world(const render::CameraIntrinsics& k,
                                              const render::RigidTransform& camera_pose) const {
  const render::RigidTransform in_camera = pose_in_camera(k);
  render::RigidTransform pose;
  pose.rotation = camera_pose.rotation * in_camera.rotation;
  pose.translation = camera_pose.apply(in_camera.translation);
  pose.from_frame = "grasp";
  pose.to_frame = camera_pose.to_frame;
  return pose;
}

Eigen::Matrix<double, 7, 1> Grasp2D::hand_pose(const render::CameraIntrinsics& k) const {
  double a = std::fmod(angle, 2 * std::numbers::pi);
  if (a < 0) a += 2 * std::numbers::pi;
  Eigen::Matrix<double, 7, 1> row;
  row << center.y(), center.x(), depth, a, center.y() - k.cy, center.x() - k.cx, width_px(k);
  return row;
}

Grasp2D Grasp2D::from_hand_pose(const Eigen::Matrix<double, 7, 1>& row,
                                const render::CameraIntrinsics& k) {
  Grasp2D g;
  g.center = {row[1], row[0]};
  g.depth = row[2];
  g.angle = row[3];
  // Inverse of width_px: the pixel distance of two points `width` apart at the depth.
  const double px_per_metre =
      (k.project({1.0, 0.0, g.depth}) - k.project({0.0, 0.0, g.depth})).norm();
  g.width = row[6] / px_per_metre;
  return g;
}

}  // namespace graspscope::sessions
