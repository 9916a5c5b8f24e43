#include "graspscope/render/rigid_transform.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/input_bounds.hpp"

namespace graspscope::render {

Eigen::Isometry3d RigidTransform::isometry() const {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = rotation;
  iso.translation() = translation;
  return iso;
}

RigidTransform RigidTransform::inverse() const {
  return {rotation.transpose(), -(rotation.transpose() * translation), to_frame, from_frame};
}

RigidTransform look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(up);
  if (x.norm() < 1e-9) x = z.cross(Eigen::Vector3d::UnitY());  // looking along up: any x will do
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  RigidTransform pose;
  pose.rotation.col(0) = x;
  pose.rotation.col(1) = y;
  pose.rotation.col(2) = z;
  pose.translation = eye;
  return pose;
}

RigidTransform read_transform(const std::filesystem::path& path) {
  std::istringstream in(read_file(path));
  RigidTransform tf;
  if (!std::getline(in, tf.from_frame) || !std::getline(in, tf.to_frame))
    throw_file_error(path,
                     "expected the frame names (from_frame, to_frame) on the first two lines");
  auto strip = [](std::string& s) {
    while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
  };
  strip(tf.from_frame);
  strip(tf.to_frame);
  double values[12];
  for (int i = 0; i < 12; ++i) {
    if (!(in >> values[i]) || !std::isfinite(values[i]))
      throw_file_error(path,
                       "expected 12 finite numbers (translation, then 3 rotation rows) after "
                       "the frame names, number " +
                           std::to_string(i + 1) + " is missing or bad");
  }
  tf.translation = Eigen::Vector3d(values[0], values[1], values[2]);
  if (tf.translation.cwiseAbs().maxCoeff() > kMaxMetres)
    throw_file_error(path, "the translation must be within +-1000 m on each axis");
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) tf.rotation(r, c) = values[3 + 3 * r + c];
  }
  const double orthogonality =
      (tf.rotation * tf.rotation.transpose() - Eigen::Matrix3d::Identity()).norm();
  if (orthogonality > 1e-4 || tf.rotation.determinant() < 0)
    throw_file_error(path, "the rotation is not a proper rotation matrix (R R^T - I has norm " +
                               std::to_string(orthogonality) + ")");
  // autolab_core writes 6 decimals; re-orthonormalise so downstream maths stays exact.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(tf.rotation, Eigen::ComputeFullU | Eigen::ComputeFullV);
  tf.rotation = svd.matrixU() * svd.matrixV().transpose();
  return tf;
}

void write_transform(const RigidTransform& tf, const std::filesystem::path& path) {
  std::string text = tf.from_frame + "\n" + tf.to_frame + "\n";
  // Values that round to zero print as 0, never -0.
  auto clean = [](double v) { return std::abs(v) < 5e-10 ? 0.0 : v; };
  auto add_row = [&](double a, double b, double c) {
    char line[128];
    std::snprintf(line, sizeof line, "%.9f %.9f %.9f\n", clean(a), clean(b), clean(c));
    text += line;
  };
  add_row(tf.translation.x(), tf.translation.y(), tf.translation.z());
  for (int r = 0; r < 3; ++r) add_row(tf.rotation(r, 0), tf.rotation(r, 1), tf.rotation(r, 2));
  write_file_atomically(path, text);
}

}  // namespace graspscope::render
