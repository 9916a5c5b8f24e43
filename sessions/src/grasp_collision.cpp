#include "graspscope/sessions/grasp_collision.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {

std::array<JawBox, 3> swept_jaws(const Eigen::Isometry3d& grasp_in_world, double reach,
                                 double width, const Gripper& gripper) {
  const Eigen::Vector3d centre = grasp_in_world.translation();
  const Eigen::Vector3d approach = grasp_in_world.linear().col(0);
  const Eigen::Vector3d axis = grasp_in_world.linear().col(1);
  std::array<JawBox, 3> jaws;
  auto place = [&](JawBox& box, const Eigen::Vector3d& box_centre, const Eigen::Vector3d& half) {
    box.pose = grasp_in_world;
    box.pose.translation() = box_centre;
    box.half_extents = half;
  };
  const double palm_reach = std::max(reach - gripper.jaw_depth, 0.0);
  place(jaws[2], centre - (reach - palm_reach / 2) * approach,
        Eigen::Vector3d(palm_reach / 2, width / 2 + gripper.jaw_width, gripper.jaw_length / 2));
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? -1.0 : 1.0;
    const Eigen::Vector3d jaw_centre =
        centre + sign * (width + gripper.jaw_width) / 2 * axis - reach / 2 * approach;
    place(jaws[side], jaw_centre,
          Eigen::Vector3d(reach / 2, gripper.jaw_width / 2, gripper.jaw_length / 2));
  }
  return jaws;
}

std::array<JawBox, 3> swept_jaws(const Grasp2D& grasp, const render::CameraIntrinsics& k,
                                 const render::RigidTransform& camera_pose,
                                 const Gripper& gripper) {
  // Grasp frame (gqcnn): x = approach (optical axis), y = jaw axis, z = x cross y. The sweep
  // runs from the camera (camera z = 0) down to the tips at the grasp depth.
  const render::RigidTransform in_camera = grasp.pose_in_camera(k);
  const double reach = in_camera.translation.z();
  return swept_jaws(camera_pose.isometry() * in_camera.isometry(), reach, grasp.width, gripper);
}

const char* collision_check_name(CollisionCheck check) {
  return check == CollisionCheck::kOccupancy ? "occupancy" : "mesh";
}

CollisionResult check_collision(const Grasp2D& grasp, const render::CameraIntrinsics& k,
                                const render::RigidTransform& camera_pose, const Gripper& gripper,
                                const render::OccupancyMap& occupancy, bool unknown_occupied) {
  CollisionResult result;
  result.check = CollisionCheck::kOccupancy;
  const auto jaws = swept_jaws(grasp, k, camera_pose, gripper);
  const render::RigidTransform world_to_camera = camera_pose.inverse();
  // Unseen space counts only inside the image's view: beside the camera the sweep is outside it.
  const auto in_view = [&](const Eigen::Vector3d& world) {
    const Eigen::Vector3d p = world_to_camera.apply(world);
    if (!(p.z() > 0)) return false;
    const Eigen::Vector2d px = k.project(p);
    return px.x() >= -0.5 && px.y() >= -0.5 && px.x() < k.width - 0.5 && px.y() < k.height - 0.5;
  };
  for (int j = 0; j < 3; ++j) {
    if (jaws[j].half_extents.x() <= 0) continue;  // no palm sweep above the scene
    if (occupancy.occupied_in_box(
            jaws[j].pose, jaws[j].half_extents,
            unknown_occupied ? in_view : std::function<bool(const Eigen::Vector3d&)>())) {
      result.in_collision = true;
      result.jaw = j;
      return result;
    }
  }
  return result;
}

namespace {

// The separating-axis test of a triangle given in the frame of an axis-aligned box centred at
// the origin: the box's 3 face normals, the triangle's normal and the 9 edge cross products.
bool triangle_intersects_local_box(const Eigen::Vector3d (&v)[3], const Eigen::Vector3d& h) {
  auto separated = [&](const Eigen::Vector3d& axis) {
    if (axis.squaredNorm() < 1e-30) return false;  // parallel edges: not an axis
    const double p0 = axis.dot(v[0]), p1 = axis.dot(v[1]), p2 = axis.dot(v[2]);
    const double radius =
        h.x() * std::abs(axis.x()) + h.y() * std::abs(axis.y()) + h.z() * std::abs(axis.z());
    return std::min({p0, p1, p2}) > radius || std::max({p0, p1, p2}) < -radius;
  };
  const Eigen::Vector3d edges[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  for (int i = 0; i < 3; ++i) {
    if (separated(Eigen::Vector3d::Unit(i))) return false;
  }
  if (separated(edges[0].cross(edges[1]))) return false;
  for (int i = 0; i < 3; ++i) {
    for (int e = 0; e < 3; ++e) {
      if (separated(Eigen::Vector3d::Unit(i).cross(edges[e]))) return false;
    }
  }
  return true;
}

// Which of the box's six slabs a point (box frame) lies beyond, one bit each: a triangle whose
// three corners share a bit lies beyond that face (the test's first three axes, decided for
// every corner once instead of for every triangle).
unsigned outside_bits(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  return (p.x() > h.x()) | (p.x() < -h.x()) << 1 | (p.y() > h.y()) << 2 | (p.y() < -h.y()) << 3 |
         (p.z() > h.z()) << 4 | (p.z() < -h.z()) << 5;
}

}  // namespace

bool triangle_intersects_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c, const JawBox& box) {
  // In the box frame the box is axis-aligned and centred; test the 13 separating axes.
  const Eigen::Isometry3d to_box = box.pose.inverse();
  const Eigen::Vector3d v[3] = {to_box * a, to_box * b, to_box * c};
  return triangle_intersects_local_box(v, box.half_extents);
}

CollisionResult check_collision(const Grasp2D& grasp, const render::Scene& scene,
                                const Gripper& gripper) {
  return check_collision(swept_jaws(grasp, scene.intrinsics, scene.camera_pose, gripper), scene);
}

namespace {

Eigen::AlignedBox3d world_box(const JawBox& box) {
  Eigen::Vector3d half;
  for (int axis = 0; axis < 3; ++axis)
    half[axis] = box.pose.linear().row(axis).cwiseAbs().dot(box.half_extents);
  return {box.pose.translation() - half, box.pose.translation() + half};
}

}  // namespace

CollisionResult check_collision(const std::array<JawBox, 3>& jaws, const render::Scene& scene) {
  std::vector<Eigen::AlignedBox3d> object_bounds;
  for (const auto& object : scene.objects) {
    Eigen::AlignedBox3d b;
    for (const auto& v : object.mesh->vertices) b.extend(object.pose * v);
    object_bounds.push_back(b);
  }
  return check_collision(jaws, scene, object_bounds);
}

CollisionResult check_collision(const std::array<JawBox, 3>& jaws, const render::Scene& scene,
                                std::span<const Eigen::AlignedBox3d> object_bounds) {
  GS_CHECK(object_bounds.size() == scene.objects.size(), "bounds for every object");
  CollisionResult result;
  result.check = CollisionCheck::kMesh;
  thread_local std::vector<Eigen::Vector3d> in_box;  // an object's corners in the box frame
  thread_local std::vector<unsigned> outside;
  for (int j = 0; j < 3 && !result.in_collision; ++j) {
    const JawBox& box = jaws[j];
    if (box.half_extents.x() <= 0) continue;
    const Eigen::AlignedBox3d bounds = world_box(box);
    // The table: the plane z = 0 under a box whose lowest corner reaches below it.
    if (scene.table.enabled && bounds.min().z() < 0.0) result.in_collision = true;
    for (std::size_t o = 0; o < scene.objects.size() && !result.in_collision; ++o) {
      const render::SceneObject& object = scene.objects[o];
      const auto& mesh = *object.mesh;
      // Objects whose bounds miss the box's are skipped before any triangle; the others' corners
      // go into the box frame once (as triangle_intersects_box() puts them there), and
      // triangles beyond one face of the box are skipped by their corners' bits.
      if (!object_bounds[o].intersects(bounds)) continue;
      const Eigen::Isometry3d to_box = box.pose.inverse();
      in_box.resize(mesh.vertices.size());
      outside.resize(mesh.vertices.size());
      for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        in_box[i] = to_box * (object.pose * mesh.vertices[i]);
        outside[i] = outside_bits(in_box[i], box.half_extents);
      }
      for (const auto& t : mesh.triangles) {
        if (outside[t[0]] & outside[t[1]] & outside[t[2]]) continue;
        const Eigen::Vector3d v[3] = {in_box[t[0]], in_box[t[1]], in_box[t[2]]};
        if (triangle_intersects_local_box(v, box.half_extents)) {
          result.in_collision = true;
          break;
        }
      }
    }
    if (result.in_collision) result.jaw = j;
  }
  return result;
}

}  // namespace graspscope::sessions
