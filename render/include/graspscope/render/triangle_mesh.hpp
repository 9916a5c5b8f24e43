// The toolkit's one mesh type: an indexed triangle mesh in metres, plus the geometry helpers that
// need no state (bounding box, transforms, surface area).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "graspscope/render/export.hpp"

namespace graspscope::render {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;   // metres
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices, counter-clockwise = outward
};

GRASPSCOPE_RENDER_API Eigen::AlignedBox3d bounding_box(const TriangleMesh& mesh);
GRASPSCOPE_RENDER_API TriangleMesh transformed(const TriangleMesh& mesh,
                                               const Eigen::Isometry3d& transform);
GRASPSCOPE_RENDER_API void scale_in_place(TriangleMesh& mesh, double factor);
GRASPSCOPE_RENDER_API double surface_area(const TriangleMesh& mesh);
// Appends other's triangles (a scene made of several closed parts stays closed).
GRASPSCOPE_RENDER_API void append(TriangleMesh& mesh, const TriangleMesh& other);

}  // namespace graspscope::render
