// Rays against a triangle mesh through an Embree BVH: where a jaw closing along its axis first
// touches the surface. Hits carry the exact point (refined in double precision on the hit
// triangle's plane) and that triangle's outward unit normal.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>

#include "graspscope/render/export.hpp"
#include "graspscope/render/triangle_mesh.hpp"

namespace graspscope::render {

struct RayHit {
  Eigen::Vector3d point;           // metres, mesh frame
  Eigen::Vector3d outward_normal;  // unit, of the triangle hit (its winding is outward)
  double distance = 0.0;           // metres along the ray
  int triangle = -1;
};

class GRASPSCOPE_RENDER_API MeshRayCaster {
 public:
  // Keeps a copy of what it needs; the mesh may go afterwards. Error for a mesh without
  // triangles.
  explicit MeshRayCaster(const TriangleMesh& mesh);
  ~MeshRayCaster();
  MeshRayCaster(MeshRayCaster&&) noexcept;
  MeshRayCaster& operator=(MeshRayCaster&&) noexcept;

  // The nearest hit with distance in (0, max_distance] along the unit direction; thread-safe.
  std::optional<RayHit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             double max_distance) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace graspscope::render
