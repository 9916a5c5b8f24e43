// Randomised camera poses about an object on a table, as Dex-Net's planar-worksurface sampler:
// a point on a viewsphere (radius, elevation from the table normal, azimuth), a roll about the
// optical axis, and an offset of the looked-at point in the table plane. Angles in radians.
#pragma once

#include <Eigen/Core>
#include <string>

#include "graspscope/core/random_stream.hpp"
#include "graspscope/render/export.hpp"
#include "graspscope/render/rigid_transform.hpp"

namespace graspscope::render {

struct GRASPSCOPE_RENDER_API ViewsphereRanges {
  double min_radius = 0.65, max_radius = 0.75;                              // metres
  double min_elevation = 0.1 * M_PI / 180, max_elevation = 5 * M_PI / 180;  // from +z
  double min_azimuth = 0.0, max_azimuth = 2 * M_PI;
  double min_roll = 0.0, max_roll = 2 * M_PI;
  double min_x = -0.1, max_x = 0.1;  // metres, offset of the viewed point from the object
  double min_y = -0.1, max_y = 0.1;
  void validate(const std::string& source) const;
};

struct ViewSample {
  double radius, elevation, azimuth, roll, x, y;
  RigidTransform camera_pose;  // camera -> world
};

// The pose for one set of viewsphere coordinates, looking at object_xy + (x, y).
GRASPSCOPE_RENDER_API RigidTransform viewsphere_pose(double radius, double elevation,
                                                     double azimuth, double roll, double x,
                                                     double y, const Eigen::Vector2d& object_xy);

GRASPSCOPE_RENDER_API ViewSample sample_view(const ViewsphereRanges& ranges,
                                             const Eigen::Vector2d& object_xy,
                                             RandomStream& random);

}  // namespace graspscope::render
