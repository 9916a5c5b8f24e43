#include "graspscope/render/stable_poses.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <unordered_map>

#include "convex_hull.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/stable_id.hpp"
#include "mesh_edges.hpp"

namespace graspscope::render {
namespace {

constexpr double kCoplanarCos = 1.0 - 1e-9;  // hull triangles closer than this share a face

// Solid angle of triangle (a, b, c) seen from the origin (Van Oosterom and Strackee).
double solid_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double numerator = std::abs(a.dot(b.cross(c)));
  const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2.0 * std::atan2(numerator, denominator);
}

double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

// A planar face of the hull: the coplanar hull triangles that make it up.
struct HullFace {
  Eigen::Vector3d normal;
  std::vector<int> triangles;
  double prior = 0.0;
  double height = 0.0;  // of the centre of mass above the face's plane
  int topples_to = -1;  // -1: stable
};

// The smallest rotation taking unit n onto unit t. Eigen's FromTwoVectors takes 1 + cos from a
// dot product, which loses half the digits for nearly opposite vectors (an upward face tilted by
// 0.04 degrees rested 2e-10 off the table); |n + t|^2 / 2 keeps them.
Eigen::Matrix3d rotation_onto(const Eigen::Vector3d& n, const Eigen::Vector3d& t) {
  const Eigen::Vector3d axis = n.cross(t);
  if (axis.squaredNorm() == 0 && n.dot(t) < 0)  // exactly opposite: any half turn will do
    return Eigen::Quaterniond::FromTwoVectors(n, t).toRotationMatrix();
  Eigen::Quaterniond q((n + t).squaredNorm() / 2, axis.x(), axis.y(), axis.z());
  return q.normalized().toRotationMatrix();
}

class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int i) { return parent_[i] == i ? i : parent_[i] = find(parent_[i]); }
  void unite(int a, int b) { parent_[find(a)] = find(b); }

 private:
  std::vector<int> parent_;
};

// The merge, by a grid over the unit normals with cells two merge chords wide: the normals within
// the merge angle of one lie in the at most 2 x 2 x 2 cells its chord reaches, so a sphere's 100k
// hull faces merge in linear time rather than with 10^10 comparisons.
// A face that holds, with the probability that flows to it: light to sort and merge; the poses
// are built for the survivors only.
struct Resting {
  double probability = 0.0;
  Eigen::Vector3d face_normal;
  int face = -1;
};

std::vector<Resting> merge_nearby_poses(const std::vector<Resting>& poses) {
  const double merge_cos = std::cos(kStablePoseMergeAngle);
  // A little over the chord of the merge angle, so that rounding cannot hide a pair at exactly
  // the merge angle.
  const double reach = 1.01 * 2 * std::sin(kStablePoseMergeAngle / 2);
  const double cell = 2 * reach;
  using Cell = std::array<std::int64_t, 3>;
  auto index = [&](double x) { return static_cast<std::int64_t>(std::floor(x / cell)); };
  struct CellHash {
    std::size_t operator()(const Cell& c) const {
      return static_cast<std::size_t>((c[0] * 73856093) ^ (c[1] * 19349663) ^ (c[2] * 83492791));
    }
  };
  std::unordered_map<Cell, std::vector<std::size_t>, CellHash> grid;  // poses in ascending order
  grid.reserve(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d& n = poses[i].face_normal;
    grid[{index(n.x()), index(n.y()), index(n.z())}].push_back(i);
  }

  std::vector<Resting> merged;
  std::vector<bool> absorbed(poses.size(), false);
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (absorbed[i]) continue;
    const Eigen::Vector3d& n = poses[i].face_normal;
    near.clear();
    for (std::int64_t x = index(n.x() - reach); x <= index(n.x() + reach); ++x) {
      for (std::int64_t y = index(n.y() - reach); y <= index(n.y() + reach); ++y) {
        for (std::int64_t z = index(n.z() - reach); z <= index(n.z() + reach); ++z) {
          const auto it = grid.find({x, y, z});
          if (it == grid.end()) continue;
          for (const std::size_t j : it->second) {
            if (j > i && !absorbed[j] && n.dot(poses[j].face_normal) >= merge_cos)
              near.push_back(j);
          }
        }
      }
    }
    // Summed in the order of the poses, as a plain scan over them would.
    std::sort(near.begin(), near.end());
    Resting representative = poses[i];
    for (const std::size_t j : near) {
      absorbed[j] = true;
      representative.probability += poses[j].probability;
    }
    merged.push_back(representative);
  }
  return merged;
}

}  // namespace

std::vector<StablePose> stable_poses(const TriangleMesh& mesh, const Eigen::Vector3d& com,
                                     double min_probability) {
  const auto& points = mesh.vertices;
  const std::vector<Eigen::Vector3i> tris = convex_hull_triangles(points);
  const int n = static_cast<int>(tris.size());
  std::vector<Eigen::Vector3d> normals(n);
  for (int i = 0; i < n; ++i) {
    const auto& t = tris[i];
    normals[i] = (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]).normalized();
  }

  // neighbour[i][k]: the hull triangle across edge k of triangle i (a hull is closed, so every
  // edge has exactly two triangles).
  std::vector<Eigen::Vector3i> neighbour(n, Eigen::Vector3i::Constant(-1));
  const std::vector<EdgeUse> uses = sorted_edge_uses(tris);
  for (std::size_t u = 0; u + 1 < uses.size(); ++u) {
    if (uses[u].key != uses[u + 1].key) continue;
    neighbour[uses[u].triangle][uses[u].corner] = uses[u + 1].triangle;
    neighbour[uses[u + 1].triangle][uses[u + 1].corner] = uses[u].triangle;
  }
  UnionFind groups(n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      GS_CHECK(neighbour[i][k] >= 0, "convex hull is not closed");
      if (normals[i].dot(normals[neighbour[i][k]]) > kCoplanarCos) groups.unite(i, neighbour[i][k]);
    }
  }
  std::vector<int> face_of_root(n, -1);
  std::vector<HullFace> faces;
  std::vector<int> face_of(n);
  for (int i = 0; i < n; ++i) {
    int& face = face_of_root[groups.find(i)];
    if (face < 0) {
      face = static_cast<int>(faces.size());
      faces.push_back({normals[i], {}, 0.0, -1});
    }
    faces[face].triangles.push_back(i);
    face_of[i] = face;
  }

  for (std::size_t f = 0; f < faces.size(); ++f) {
    HullFace& face = faces[f];
    for (int i : face.triangles) {
      const auto& t = tris[i];
      face.prior += solid_angle(points[t[0]] - com, points[t[1]] - com, points[t[2]] - com);
    }
    face.prior /= 4.0 * std::numbers::pi;

    // Project the centre of mass onto the face plane; the face holds when it lands inside.
    const Eigen::Vector3d& any = points[tris[face.triangles[0]][0]];
    face.height = -(com - any).dot(face.normal);
    const Eigen::Vector3d p = com - (com - any).dot(face.normal) * face.normal;
    const double tolerance = 1e-12 * (1.0 + (com - any).squaredNorm());
    bool inside = false;
    double nearest = std::numeric_limits<double>::infinity();
    for (int i : face.triangles) {
      const auto& t = tris[i];
      bool in_triangle = true;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d& a = points[t[k]];
        const Eigen::Vector3d& b = points[t[(k + 1) % 3]];
        if ((b - a).cross(p - a).dot(face.normal) < -tolerance) in_triangle = false;
        // Boundary edges of the face are those whose other triangle lies in another face.
        const int other = neighbour[i][k];
        if (face_of[other] == static_cast<int>(f)) continue;
        const double distance = point_segment_distance(p, a, b);
        if (distance < nearest) {
          nearest = distance;
          face.topples_to = face_of[other];
        }
      }
      inside = inside || in_triangle;
    }
    if (inside) face.topples_to = -1;
  }

  // Toppling lowers the centre of mass, so chains should end; should rounding close a loop, the
  // loop's lowest face holds, so that no probability is lost.
  const int face_count = static_cast<int>(faces.size());
  std::vector<int> walked_from(face_count, -1);
  for (int f = 0; f < face_count; ++f) {
    int at = f;
    while (at >= 0 && walked_from[at] < 0) {
      walked_from[at] = f;
      at = faces[at].topples_to;
    }
    if (at < 0 || walked_from[at] != f) continue;  // reached a sink, or a chain walked before
    int lowest = at;
    for (int x = faces[at].topples_to; x != at; x = faces[x].topples_to) {
      if (faces[x].height < faces[lowest].height) lowest = x;
    }
    faces[lowest].topples_to = -1;
  }

  // Flow every face's prior down its topple chain to the face that holds.
  std::map<int, double> sink_probability;
  for (int f = 0; f < face_count; ++f) {
    int at = f;
    while (faces[at].topples_to >= 0) at = faces[at].topples_to;
    sink_probability[at] += faces[f].prior;
  }

  std::vector<Resting> resting;
  for (const auto& [f, probability] : sink_probability)
    resting.push_back({probability, faces[f].normal, f});
  const auto more_probable = [](const Resting& a, const Resting& b) {
    return a.probability > b.probability;
  };
  std::stable_sort(resting.begin(), resting.end(), more_probable);
  // Nearly coplanar hull facets (a face that is not quite flat in the file) are one resting pose:
  // each pose, most probable first, absorbs the less probable ones whose face normals lie within
  // the merge angle of its own. Absorbing is not chained, so finely tessellated curved surfaces
  // merge no more than one merge angle around each representative.
  resting = merge_nearby_poses(resting);
  std::stable_sort(resting.begin(), resting.end(), more_probable);
  std::erase_if(resting, [&](const Resting& r) { return r.probability < min_probability; });
  GS_CHECK(!resting.empty() || min_probability > 0, "no stable pose on a closed hull");

  std::vector<StablePose> poses;
  poses.reserve(resting.size());
  for (const Resting& r : resting) {
    StablePose pose;
    pose.probability = r.probability;
    pose.face_normal = r.face_normal;
    const Eigen::Matrix3d rotation = rotation_onto(r.face_normal, -Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d rotated_com = rotation * com;
    const double floor = (rotation * points[tris[faces[r.face].triangles[0]][0]]).z();
    pose.pose.linear() = rotation;
    pose.pose.translation() = Eigen::Vector3d(-rotated_com.x(), -rotated_com.y(), -floor);
    poses.push_back(pose);
  }
  return poses;
}

std::string stable_pose_key(const TriangleMesh& mesh) {
  constexpr std::string_view kMethod = "graspscope stable poses 1: hull, topple, 0.5 degree merge";
  std::string bytes(kMethod);
  const auto add = [&](const void* data, std::size_t size) {
    bytes.append(static_cast<const char*>(data), size);
  };
  const std::uint64_t counts[] = {mesh.vertices.size(), mesh.triangles.size()};
  add(counts, sizeof counts);
  for (const Eigen::Vector3d& v : mesh.vertices) add(v.data(), 3 * sizeof(double));
  for (const Eigen::Vector3i& t : mesh.triangles) add(t.data(), 3 * sizeof(int));
  return stable_id(bytes);
}

StablePose modelled_pose(const TriangleMesh& mesh, const Eigen::Vector3d& center_of_mass) {
  GS_CHECK(!mesh.vertices.empty(), "a mesh with vertices");
  StablePose pose;
  pose.probability = 1.0;
  pose.face_normal = -Eigen::Vector3d::UnitZ();
  pose.pose.translation() =
      Eigen::Vector3d(-center_of_mass.x(), -center_of_mass.y(), -bounding_box(mesh).min().z());
  return pose;
}

}  // namespace graspscope::render
