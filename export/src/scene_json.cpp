#include "graspscope/export/scene_json.hpp"

#include <cmath>
#include <string>

#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/render/camera_json.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;

namespace {

nlohmann::json vector_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::json scene_json(const sessions::BuiltScene& built) {
  nlohmann::json objects = nlohmann::json::array();
  for (std::size_t i = 0; i < built.objects.size(); ++i) {
    const auto& o = built.objects[i];
    nlohmann::json poses = nlohmann::json::array();
    for (const auto& p : o.stable_poses) {
      poses.push_back({{"probability", p.probability},
                       {"face_normal", vector_json(p.face_normal)},
                       {"pose_object_to_table", render::transform_json(p.pose)}});
    }
    // A solid's mass and inertia need a closed mesh; an open one has only a surface centroid.
    nlohmann::json inertia = nullptr, mass = nullptr;
    if (!o.mass.from_surface) {
      mass = o.mass.mass;
      inertia = nlohmann::json::array();
      for (int r = 0; r < 3; ++r)
        inertia.push_back({o.mass.inertia(r, 0), o.mass.inertia(r, 1), o.mass.inertia(r, 2)});
    }
    objects.push_back(
        {{"name", o.name},
         {"id", built.scene.objects[i].id},
         {"mesh", o.mesh.string()},
         {"mesh_hash",
          o.stable_pose_key.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.stable_pose_key)},
         {"vertices", o.vertex_count},
         {"triangles", o.triangle_count},
         {"closed", o.mass.closed},
         {"from_surface", o.mass.from_surface},
         {"volume_m3", o.mass.volume},
         {"mass_kg", mass},
         {"density_kg_m3", sessions::kObjectDensity},
         {"center_of_mass_m", vector_json(o.mass.center_of_mass)},
         {"inertia_kg_m2", inertia},
         {"bounding_box_m",
          {vector_json(o.mass.bounding_box.min()), vector_json(o.mass.bounding_box.max())}},
         {"stable_pose", o.stable_pose},
         {"as_modelled", o.as_modelled},
         {"stable_poses", poses},
         {"pose_object_to_world", render::transform_json(built.scene.objects[i].pose)},
         {"warnings", o.warnings}});
  }
  return {{"objects", objects},
          {"table", built.scene.table.enabled},
          {"camera", render::camera_json(built.scene.intrinsics, built.scene.camera_pose)}};
}

sessions::KnownStablePoses read_known_stable_poses(const fs::path& file) {
  const nlohmann::json j = read_json_file(file);
  const auto fail = [&](const std::string& key, const std::string& what) {
    throw_file_error(file, key + ": " + what);
  };
  if (!j.is_object() || !j.contains("objects") || !j["objects"].is_array())
    fail("objects", "expected an array of objects");
  sessions::KnownStablePoses known;
  for (std::size_t i = 0; i < j["objects"].size(); ++i) {
    const nlohmann::json& o = j["objects"][i];
    const std::string at = "objects[" + std::to_string(i) + "]";
    if (!o.is_object()) fail(at, "expected an object");
    if (!o.contains("mesh_hash") || o["mesh_hash"].is_null()) continue;  // rests as modelled
    const nlohmann::json& hash = o["mesh_hash"];
    if (!hash.is_string() || hash.get<std::string>().size() != 16 ||
        hash.get<std::string>().find_first_not_of("0123456789abcdef") != std::string::npos)
      fail(at + ".mesh_hash", "expected 16 hex digits");
    if (!o.contains("stable_poses") || !o["stable_poses"].is_array() || o["stable_poses"].empty())
      fail(at + ".stable_poses", "expected a list of at least one pose");
    std::vector<render::StablePose> poses;
    for (std::size_t k = 0; k < o["stable_poses"].size(); ++k) {
      const nlohmann::json& p = o["stable_poses"][k];
      const std::string key = at + ".stable_poses[" + std::to_string(k) + "]";
      if (!p.is_object() || !p.contains("probability") || !p["probability"].is_number() ||
          !p.contains("face_normal") || !p.contains("pose_object_to_table"))
        fail(key, "expected probability, face_normal and pose_object_to_table");
      render::StablePose pose;
      pose.probability = p["probability"].get<double>();
      if (!(pose.probability >= 0.0 && pose.probability <= 1.0))
        fail(key + ".probability", "expected a number from 0 to 1");
      if (!poses.empty() && pose.probability > poses.back().probability)
        fail(key + ".probability", "expected the poses most probable first");
      const nlohmann::json& n = p["face_normal"];
      if (!n.is_array() || n.size() != 3 || !n[0].is_number() || !n[1].is_number() ||
          !n[2].is_number())
        fail(key + ".face_normal", "expected 3 numbers");
      pose.face_normal = {n[0].get<double>(), n[1].get<double>(), n[2].get<double>()};
      if (!pose.face_normal.allFinite() || std::abs(pose.face_normal.norm() - 1.0) > 1e-6)
        fail(key + ".face_normal", "expected a unit vector");
      pose.pose = render::transform_from_json(p["pose_object_to_table"],
                                              file.string() + ": " + key + ".pose_object_to_table",
                                              "mesh", "table")
                      .isometry();
      poses.push_back(pose);
    }
    known.emplace(hash.get<std::string>(), std::move(poses));
  }
  return known;
}

}  // namespace graspscope::exporting
