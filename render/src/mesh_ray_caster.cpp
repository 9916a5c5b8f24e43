#include "graspscope/render/mesh_ray_caster.hpp"

#include <limits>
#include <vector>

#include "embree_device.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::render {

struct MeshRayCaster::State {
  RTCScene scene = nullptr;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<Eigen::Vector3d> normals;  // outward unit normal per triangle (zero if degenerate)

  ~State() {
    if (scene != nullptr) rtcReleaseScene(scene);
  }
};

MeshRayCaster::MeshRayCaster(const TriangleMesh& mesh) : state_(std::make_unique<State>()) {
  if (mesh.triangles.empty()) throw Error("ray casting needs a mesh with triangles");
  State& s = *state_;
  s.vertices = mesh.vertices;
  s.triangles = mesh.triangles;
  s.normals.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d n =
        (s.vertices[t[1]] - s.vertices[t[0]]).cross(s.vertices[t[2]] - s.vertices[t[0]]);
    const double norm = n.norm();
    s.normals.push_back(norm > 0 ? Eigen::Vector3d(n / norm) : Eigen::Vector3d::Zero());
  }

  RTCDevice device = embree_device();
  s.scene = rtcNewScene(device);
  // Robust traversal: grasps along axes often meet edges and vertices exactly.
  rtcSetSceneFlags(s.scene, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                        RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                        s.vertices.size()));
  auto* i = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0,
                                                           RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                           s.triangles.size()));
  GS_CHECK(v != nullptr && i != nullptr, "Embree could not allocate the mesh buffers");
  for (std::size_t k = 0; k < s.vertices.size(); ++k)
    for (int c = 0; c < 3; ++c) v[3 * k + c] = static_cast<float>(s.vertices[k][c]);
  for (std::size_t k = 0; k < s.triangles.size(); ++k)
    for (int c = 0; c < 3; ++c) i[3 * k + c] = static_cast<unsigned>(s.triangles[k][c]);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(s.scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(s.scene);
}

MeshRayCaster::~MeshRayCaster() = default;
MeshRayCaster::MeshRayCaster(MeshRayCaster&&) noexcept = default;
MeshRayCaster& MeshRayCaster::operator=(MeshRayCaster&&) noexcept = default;

std::optional<RayHit> MeshRayCaster::cast(const Eigen::Vector3d& origin,
                                          const Eigen::Vector3d& direction,
                                          double max_distance) const {
  const State& s = *state_;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit query{};
  query.ray.org_x = static_cast<float>(origin.x());
  query.ray.org_y = static_cast<float>(origin.y());
  query.ray.org_z = static_cast<float>(origin.z());
  query.ray.dir_x = static_cast<float>(direction.x());
  query.ray.dir_y = static_cast<float>(direction.y());
  query.ray.dir_z = static_cast<float>(direction.z());
  query.ray.tnear = 0.0f;
  query.ray.tfar = static_cast<float>(max_distance);
  query.ray.mask = std::numeric_limits<unsigned>::max();
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(s.scene, &context, &query);
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;

  RayHit hit;
  hit.triangle = static_cast<int>(query.hit.primID);
  hit.outward_normal = s.normals[hit.triangle];
  hit.distance = query.ray.tfar;
  // Refine the distance on the triangle's plane in double precision.
  const double along = hit.outward_normal.dot(direction);
  if (along != 0.0) {
    const Eigen::Vector3d& a = s.vertices[s.triangles[hit.triangle][0]];
    const double t = hit.outward_normal.dot(a - origin) / along;
    if (t > 0.0 && t <= max_distance) hit.distance = t;
  }
  hit.point = origin + hit.distance * direction;
  return hit;
}

}  // namespace graspscope::render
