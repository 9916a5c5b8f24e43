#include "graspscope/render/mesh_orientation.hpp"

#include <array>
#include <cmath>
#include <utility>

#include "mesh_edges.hpp"

namespace graspscope::render {
namespace {

// Closed parts: their volume's sign is exact, so only rounding is ruled out. Open parts: the
// volume depends on the reference point through the missing caps, so it must clearly dominate.
constexpr double kClosedVolumeFraction = 1e-9;
constexpr double kOpenVolumeFraction = 1e-2;

struct Neighbour {
  int triangle = -1;
  bool same_direction = false;  // both triangles run the shared edge the same way: they disagree
};

// Six times the signed volume of the cone from ref over triangle t, wound as given.
double six_cone_volume(const TriangleMesh& mesh, const Eigen::Vector3i& t,
                       const Eigen::Vector3d& ref) {
  const Eigen::Vector3d a = mesh.vertices[t[0]] - ref;
  return a.dot((mesh.vertices[t[1]] - ref).cross(mesh.vertices[t[2]] - ref));
}

double triangle_area(const TriangleMesh& mesh, const Eigen::Vector3i& t) {
  const Eigen::Vector3d& a = mesh.vertices[t[0]];
  return 0.5 * (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
}

}  // namespace

OrientationReport orient_outward(TriangleMesh& mesh) {
  const int n = static_cast<int>(mesh.triangles.size());
  std::vector<std::array<Neighbour, 3>> neighbours(n);
  const std::vector<EdgeUse> uses = sorted_edge_uses(mesh.triangles);
  struct Link {
    int a, b;
    bool same_direction;
  };
  std::vector<Link> links;
  for (std::size_t begin = 0, end = 0; begin < uses.size(); begin = end) {
    for (end = begin; end < uses.size() && uses[end].key == uses[begin].key;) ++end;
    if (end - begin != 2) continue;  // boundary or non-manifold: no winding to agree with
    const EdgeUse &u = uses[begin], &v = uses[begin + 1];
    const bool same = u.forward == v.forward;
    neighbours[u.triangle][u.corner] = {v.triangle, same};
    neighbours[v.triangle][v.corner] = {u.triangle, same};
    links.push_back({u.triangle, v.triangle, same});
  }

  // flip[t]: whether t must be reversed to agree with the first triangle of its part.
  std::vector<int> flip(n, -1), part_of(n, -1);
  std::vector<std::vector<int>> parts;
  for (int seed = 0; seed < n; ++seed) {
    if (flip[seed] >= 0) continue;
    const int part = static_cast<int>(parts.size());
    parts.push_back({seed});
    flip[seed] = 0;
    part_of[seed] = part;
    for (std::size_t next = 0; next < parts[part].size(); ++next) {
      const int t = parts[part][next];
      for (const Neighbour& nb : neighbours[t]) {
        if (nb.triangle < 0 || flip[nb.triangle] >= 0) continue;
        flip[nb.triangle] = flip[t] ^ static_cast<int>(nb.same_direction);
        part_of[nb.triangle] = part;
        parts[part].push_back(nb.triangle);
      }
    }
  }

  OrientationReport report;
  report.parts = parts.size();
  std::vector<bool> conflicted(parts.size(), false);
  for (const Link& l : links) {
    if ((flip[l.a] ^ flip[l.b]) != static_cast<int>(l.same_direction)) {
      ++report.conflicting_edges;
      conflicted[part_of[l.a]] = true;
    }
  }

  for (std::size_t p = 0; p < parts.size(); ++p) {
    const std::vector<int>& members = parts[p];
    Eigen::AlignedBox3d box;
    bool closed = !conflicted[p];
    for (int t : members) {
      for (int k = 0; k < 3; ++k) {
        box.extend(mesh.vertices[mesh.triangles[t][k]]);
        closed = closed && neighbours[t][k].triangle >= 0;
      }
    }
    const Eigen::Vector3d ref = box.center();
    double six_volume = 0, area = 0, flipped_area = 0;
    for (int t : members) {
      const double a = triangle_area(mesh, mesh.triangles[t]);
      const double v = six_cone_volume(mesh, mesh.triangles[t], ref);
      six_volume += flip[t] ? -v : v;
      area += a;
      if (flip[t]) flipped_area += a;
    }
    const double fraction = closed ? kClosedVolumeFraction : kOpenVolumeFraction;
    bool invert;  // reverse the whole part after agreement
    if (std::abs(six_volume / 6) > fraction * area * box.diagonal().norm()) {
      invert = six_volume < 0;
    } else {
      invert = flipped_area > area - flipped_area;
      ++report.undecided_parts;
    }
    // Measured against the file: more than half the area reversed means the part was inside out.
    const double reversed_area = invert ? area - flipped_area : flipped_area;
    const bool inside_out = reversed_area > area - reversed_area;
    if (inside_out) ++report.inside_out_parts;
    std::size_t reversed = 0;
    for (int t : members) {
      if (!(flip[t] ^ static_cast<int>(invert))) continue;
      std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
      ++reversed;
    }
    report.flipped_triangles += reversed;
    // In an inside-out part the triangles left alone are the ones that disagreed with the file's
    // majority; otherwise those reversed are.
    report.disagreeing_triangles += inside_out ? members.size() - reversed : reversed;
  }
  return report;
}

std::vector<std::string> orientation_warnings(const OrientationReport& report) {
  std::vector<std::string> out;
  if (report.inside_out_parts > 0)
    out.push_back(std::to_string(report.inside_out_parts) + " of " + std::to_string(report.parts) +
                  " parts wound inward (negative signed volume) and were turned outward");
  if (report.disagreeing_triangles > 0)
    out.push_back(std::to_string(report.disagreeing_triangles) +
                  " triangles wound against their neighbours and were flipped to agree");
  if (report.conflicting_edges > 0)
    out.push_back(std::to_string(report.conflicting_edges) +
                  " edges cannot be wound consistently (the surface is not orientable); contacts "
                  "and volumes near them may be wrong");
  if (report.undecided_parts > 0 && report.flipped_triangles > 0)
    out.push_back(std::to_string(report.undecided_parts) +
                  " open parts enclose no clear volume, so their outside is unknown: the winding "
                  "most of their area had was kept");
  return out;
}

}  // namespace graspscope::render
