#include "graspscope/render/mass_properties.hpp"

#include <cmath>

#include "graspscope/core/error.hpp"
#include "graspscope/render/mesh_orientation.hpp"
#include "mesh_edges.hpp"

namespace graspscope::render {
namespace {

// Integrals of 1, x and x x^T over a simplex with corners p (tetrahedron or triangle), scaled by
// its measure: for n+1 corners, integral x x^T = measure / ((n+1)(n+2)) (sum p p^T + s s^T).
struct Moments {
  double measure = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
};

void accumulate(Moments& m, double measure, const Eigen::Vector3d* corners, int count) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  for (int i = 0; i < count; ++i) {
    sum += corners[i];
    outer += corners[i] * corners[i].transpose();
  }
  const double n = count - 1;  // dimension of the simplex
  m.measure += measure;
  m.first += measure * sum / count;
  m.second += measure / ((n + 1) * (n + 2)) * (outer + sum * sum.transpose());
}

void finish(const Moments& m, double density, MassProperties& out) {
  out.mass = density * m.measure;
  out.center_of_mass = m.first / m.measure;
  const Eigen::Matrix3d about_com =
      density * (m.second - m.measure * out.center_of_mass * out.center_of_mass.transpose());
  out.inertia = about_com.trace() * Eigen::Matrix3d::Identity() - about_com;
}

}  // namespace

EdgeReport edge_report(const TriangleMesh& mesh) {
  // A closed, consistently wound mesh uses each edge once in each direction.
  const std::vector<EdgeUse> uses = sorted_edge_uses(mesh.triangles);
  EdgeReport report;
  for (std::size_t begin = 0, end = 0; begin < uses.size(); begin = end) {
    int forward = 0;
    for (end = begin; end < uses.size() && uses[end].key == uses[begin].key; ++end)
      forward += uses[end].forward;
    const std::size_t total = end - begin;
    if (total == 1) ++report.boundary_edges;
    if (total > 2) ++report.nonmanifold_edges;
    if (total == 2 && forward != 1) ++report.misoriented_edges;
  }
  return report;
}

MassProperties mass_properties(const TriangleMesh& input, double density) {
  GS_CHECK(density > 0, "density must be positive");
  // Oriented first (a loaded mesh already is) so that inside-out and mixed-winding copies
  // integrate to the same solid as the original.
  TriangleMesh mesh = input;
  MassProperties out;
  out.warnings = orientation_warnings(orient_outward(mesh));
  out.bounding_box = bounding_box(mesh);
  out.area = surface_area(mesh);
  const EdgeReport edges = edge_report(mesh);
  out.closed = edges.closed();

  if (out.closed) {
    // Signed tetrahedra from a reference point inside the bounding box keep the sums well
    // conditioned for meshes far from their origin.
    const Eigen::Vector3d ref = out.bounding_box.center();
    Moments m;
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3d corners[4] = {ref, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                          mesh.vertices[t[2]]};
      const double volume =
          (corners[1] - ref).dot((corners[2] - ref).cross(corners[3] - ref)) / 6.0;
      accumulate(m, volume, corners, 4);
    }
    if (m.measure > 1e-18) {
      out.volume = m.measure;
      finish(m, density, out);
      return out;
    }
    out.warnings.push_back("the closed mesh encloses no volume");
  } else {
    out.warnings.push_back(
        "mesh is not closed (" + std::to_string(edges.boundary_edges) + " boundary, " +
        std::to_string(edges.nonmanifold_edges) + " non-manifold, " +
        std::to_string(edges.misoriented_edges) +
        " inconsistently wound edges): centre of mass and inertia are those of a thin shell of "
        "its surface");
  }
  out.from_surface = true;
  out.volume = 0.0;
  Moments m;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d corners[3] = {mesh.vertices[t[0]], mesh.vertices[t[1]],
                                        mesh.vertices[t[2]]};
    const double area = 0.5 * (corners[1] - corners[0]).cross(corners[2] - corners[0]).norm();
    accumulate(m, area, corners, 3);
  }
  if (!(m.measure > 0)) throw Error("mesh has no surface area (every triangle is degenerate)");
  finish(m, density, out);
  return out;
}

}  // namespace graspscope::render
