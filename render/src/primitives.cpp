#include "graspscope/render/primitives.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <utility>

namespace graspscope::render {
namespace {

void orient_outward(TriangleMesh& mesh) {
  if (signed_volume(mesh) < 0) {
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  }
}

void add_quad(TriangleMesh& mesh, int a, int b, int c, int d) {
  // Quads that touch the axis collapse to triangles; skip the degenerate halves.
  auto add = [&](int i, int j, int k) {
    if (i != j && j != k && i != k) mesh.triangles.emplace_back(i, j, k);
  };
  add(a, b, c);
  add(a, c, d);
}

}  // namespace

double signed_volume(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  for (const auto& t : mesh.triangles) {
    six_volume += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  }
  return six_volume / 6.0;
}

TriangleMesh make_box(const Eigen::Vector3d& size) {
  TriangleMesh mesh;
  const Eigen::Vector3d h = size / 2;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                               (i & 4) ? h.z() : -h.z());
  }
  // Faces as quads, counter-clockwise seen from outside.
  add_quad(mesh, 0, 2, 3, 1);  // -z
  add_quad(mesh, 4, 5, 7, 6);  // +z
  add_quad(mesh, 0, 1, 5, 4);  // -y
  add_quad(mesh, 2, 6, 7, 3);  // +y
  add_quad(mesh, 0, 4, 6, 2);  // -x
  add_quad(mesh, 1, 3, 7, 5);  // +x
  return mesh;
}

TriangleMesh make_revolved(const std::vector<Eigen::Vector2d>& profile, int segments) {
  TriangleMesh mesh;
  const int n = static_cast<int>(profile.size());
  std::vector<std::vector<int>> ring(n);  // vertex index per profile point and segment
  for (int i = 0; i < n; ++i) {
    const double r = profile[i].x(), z = profile[i].y();
    if (r == 0.0) {
      ring[i].assign(segments, static_cast<int>(mesh.vertices.size()));
      mesh.vertices.emplace_back(0.0, 0.0, z);
      continue;
    }
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * std::numbers::pi * s / segments;
      ring[i].push_back(static_cast<int>(mesh.vertices.size()));
      mesh.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    for (int s = 0; s < segments; ++s) {
      const int t = (s + 1) % segments;
      add_quad(mesh, ring[i][s], ring[j][s], ring[j][t], ring[i][t]);
    }
  }
  orient_outward(mesh);
  return mesh;
}

TriangleMesh make_cylinder(double radius, double height, int segments) {
  return make_revolved(
      {{0, -height / 2}, {radius, -height / 2}, {radius, height / 2}, {0, height / 2}}, segments);
}

TriangleMesh make_sphere(double radius, int subdivisions) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh mesh;
  for (const auto& v :
       {Eigen::Vector3d(-1, g, 0), Eigen::Vector3d(1, g, 0), Eigen::Vector3d(-1, -g, 0),
        Eigen::Vector3d(1, -g, 0), Eigen::Vector3d(0, -1, g), Eigen::Vector3d(0, 1, g),
        Eigen::Vector3d(0, -1, -g), Eigen::Vector3d(0, 1, -g), Eigen::Vector3d(g, 0, -1),
        Eigen::Vector3d(g, 0, 1), Eigen::Vector3d(-g, 0, -1), Eigen::Vector3d(-g, 0, 1)}) {
    mesh.vertices.push_back(v.normalized());
  }
  mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = midpoint.emplace(key, static_cast<int>(mesh.vertices.size()));
      if (inserted) mesh.vertices.push_back((mesh.vertices[a] + mesh.vertices[b]).normalized());
      return it->second;
    };
    std::vector<Eigen::Vector3i> finer;
    for (const auto& t : mesh.triangles) {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      finer.insert(finer.end(), {{t[0], ab, ca}, {t[1], bc, ab}, {t[2], ca, bc}, {ab, bc, ca}});
    }
    mesh.triangles = std::move(finer);
  }
  scale_in_place(mesh, radius);
  orient_outward(mesh);
  return mesh;
}

TriangleMesh make_prism(const std::vector<Eigen::Vector2d>& polygon, double height) {
  TriangleMesh mesh;
  const int n = static_cast<int>(polygon.size());
  for (double z : {0.0, height}) {
    for (const auto& p : polygon) mesh.vertices.emplace_back(p.x(), p.y(), z);
  }
  for (int i = 1; i + 1 < n; ++i) {
    mesh.triangles.emplace_back(0, i + 1, i);          // bottom
    mesh.triangles.emplace_back(n, n + i, n + i + 1);  // top
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    add_quad(mesh, i, j, n + j, n + i);
  }
  orient_outward(mesh);
  return mesh;
}

TriangleMesh make_l_shape(double leg_x, double leg_y, double width, double height) {
  // The reflex corner comes first: every other vertex is visible from it.
  TriangleMesh mesh = make_prism(
      {{width, width}, {width, leg_y}, {0, leg_y}, {0, 0}, {leg_x, 0}, {leg_x, width}}, height);
  const Eigen::Vector3d centre = bounding_box(mesh).center();
  for (auto& v : mesh.vertices) v -= centre;
  return mesh;
}

TriangleMesh make_mug(double radius, double height, double wall, int segments) {
  const double inner = radius - wall;
  TriangleMesh mug = make_revolved(
      {{0, 0}, {radius, 0}, {radius, height}, {inner, height}, {inner, wall}, {0, wall}}, segments);
  // Handle: a tube swept along a half circle in the xz plane about the middle of the wall; its
  // capped ends stand upright in the middle of the wall, so nothing shows inside the cup.
  const double tube = 0.08 * height;
  const double sweep = 0.3 * height;
  const Eigen::Vector3d centre(radius - wall / 2, 0, height / 2);
  const int along = 24, around = 16;
  TriangleMesh handle;
  const double start = -0.5 * std::numbers::pi, end = 0.5 * std::numbers::pi;
  for (int i = 0; i <= along; ++i) {
    const double a = start + (end - start) * i / along;
    const Eigen::Vector3d spine = centre + sweep * Eigen::Vector3d(std::cos(a), 0, std::sin(a));
    const Eigen::Vector3d radial(std::cos(a), 0, std::sin(a));
    const Eigen::Vector3d binormal(0, 1, 0);
    for (int k = 0; k < around; ++k) {
      const double b = 2.0 * std::numbers::pi * k / around;
      handle.vertices.push_back(spine + tube * (std::cos(b) * radial + std::sin(b) * binormal));
    }
  }
  for (int i = 0; i < along; ++i) {
    for (int k = 0; k < around; ++k) {
      const int k1 = (k + 1) % around;
      add_quad(handle, i * around + k, (i + 1) * around + k, (i + 1) * around + k1,
               i * around + k1);
    }
  }
  // Caps: fans around the spine end points.
  for (int end_ring : {0, along}) {
    const int hub = static_cast<int>(handle.vertices.size());
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = 0; k < around; ++k) sum += handle.vertices[end_ring * around + k];
    handle.vertices.push_back(sum / around);
    for (int k = 0; k < around; ++k) {
      const int a = end_ring * around + k, b = end_ring * around + (k + 1) % around;
      if (end_ring == 0) {
        handle.triangles.emplace_back(hub, a, b);
      } else {
        handle.triangles.emplace_back(hub, b, a);
      }
    }
  }
  orient_outward(handle);
  append(mug, handle);
  const Eigen::Vector3d middle = bounding_box(mug).center();
  for (auto& v : mug.vertices) v -= middle;
  return mug;
}

}  // namespace graspscope::render
