#include "graspscope/render/triangle_mesh.hpp"

namespace graspscope::render {

Eigen::AlignedBox3d bounding_box(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh.vertices) box.extend(v);
  return box;
}

TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& transform) {
  TriangleMesh out = mesh;
  for (auto& v : out.vertices) v = transform * v;
  return out;
}

void scale_in_place(TriangleMesh& mesh, double factor) {
  for (auto& v : mesh.vertices) v *= factor;
}

double surface_area(const TriangleMesh& mesh) {
  double area = 0.0;
  for (const auto& t : mesh.triangles) {
    const auto& a = mesh.vertices[t[0]];
    area += 0.5 * (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
  }
  return area;
}

void append(TriangleMesh& mesh, const TriangleMesh& other) {
  const int offset = static_cast<int>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles)
    mesh.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
}

}  // namespace graspscope::render
