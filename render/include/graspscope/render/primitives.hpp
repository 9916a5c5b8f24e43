// Closed, outward-oriented meshes the project makes itself: the analytic shapes its tests check
// geometry against, and the objects of assets/. All sizes in metres, centred on the origin.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "graspscope/render/export.hpp"
#include "graspscope/render/triangle_mesh.hpp"

namespace graspscope::render {

GRASPSCOPE_RENDER_API TriangleMesh make_box(const Eigen::Vector3d& size);
GRASPSCOPE_RENDER_API TriangleMesh make_cylinder(double radius, double height, int segments = 64);
GRASPSCOPE_RENDER_API TriangleMesh make_sphere(double radius, int subdivisions = 3);  // icosphere
// A cup of outer radius, wall and bottom thickness, with a handle on +x: a separate closed tube
// whose ends are capped in the middle of the wall. mass_properties counts the small overlap of the
// two parts twice.
GRASPSCOPE_RENDER_API TriangleMesh make_mug(double radius, double height, double wall,
                                            int segments = 64);
// An extruded L: legs of the given lengths and width, extruded by height along z.
GRASPSCOPE_RENDER_API TriangleMesh make_l_shape(double leg_x, double leg_y, double width,
                                                double height);
// Solid of revolution of a closed (r, z) profile, r >= 0, about the z axis.
GRASPSCOPE_RENDER_API TriangleMesh make_revolved(const std::vector<Eigen::Vector2d>& profile,
                                                 int segments);
// Prism over a polygon (star-shaped about its first vertex) in the xy plane, z from 0 to height.
GRASPSCOPE_RENDER_API TriangleMesh make_prism(const std::vector<Eigen::Vector2d>& polygon,
                                              double height);

// Signed volume by the divergence theorem: positive when the mesh is closed and outward.
GRASPSCOPE_RENDER_API double signed_volume(const TriangleMesh& mesh);

}  // namespace graspscope::render
