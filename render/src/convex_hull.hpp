// 3-D convex hull through Qhull (libqhull_r): outward-wound triangles over the input points.
#pragma once

#include <Eigen/Geometry>
#include <vector>

namespace graspscope::render {

// Triangles index into points; Error when the points are coplanar or fewer than four.
std::vector<Eigen::Vector3i> convex_hull_triangles(const std::vector<Eigen::Vector3d>& points);

}  // namespace graspscope::render
