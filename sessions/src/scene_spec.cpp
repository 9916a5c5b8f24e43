#include "graspscope/sessions/scene_spec.hpp"

#include <cmath>
#include <memory>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/sessions/session_spec.hpp"

namespace graspscope::sessions {
namespace fs = std::filesystem;

constexpr double kMinPoseProbability = 0.01;  // Dex-Net's cut

BuiltScene build_scene(const SceneSpec& spec, const KnownStablePoses& known) {
  BuiltScene built;
  built.scene.table.enabled = spec.table;
  built.backend = spec.camera.backend;
  built.scene.intrinsics = spec.camera.intrinsics;
  built.scene.camera_pose =
      spec.camera.pose ? *spec.camera.pose : render::top_down_camera(spec.camera.height);
  // autolab_core's convention: the pose goes from the intrinsics' frame to the world.
  built.scene.camera_pose.from_frame = spec.camera.intrinsics.frame;
  std::uint16_t next_id = 1;
  for (const ObjectSpec& object : spec.objects) {
    render::LoadedMesh loaded = render::load_mesh(object.mesh, object.load);
    PlacedObject placed;
    placed.name = object.name.empty() ? object.mesh.stem().string() : object.name;
    placed.mesh = object.mesh;
    placed.vertex_count = loaded.mesh.vertices.size();
    placed.triangle_count = loaded.mesh.triangles.size();
    placed.warnings = loaded.warnings;
    try {
      placed.mass = render::mass_properties(loaded.mesh, kObjectDensity);
      if (object.as_modelled) {
        placed.stable_poses = {render::modelled_pose(loaded.mesh, placed.mass.center_of_mass)};
      } else {
        placed.stable_pose_key = render::stable_pose_key(loaded.mesh);
        const auto it = known.find(placed.stable_pose_key);
        placed.stable_poses_known = it != known.end() && !it->second.empty();
        placed.stable_poses =
            placed.stable_poses_known
                ? it->second
                : render::stable_poses(loaded.mesh, placed.mass.center_of_mass, 0.0);
      }
    } catch (const Error& e) {
      throw_file_error(object.mesh, e.what());  // a flat or degenerate mesh
    }
    for (const auto& w : placed.mass.warnings)
      placed.warnings.push_back(object.mesh.string() + ": " + w);
    placed.as_modelled = object.as_modelled;
    placed.stable_pose = object.stable_pose;
    auto refuse = [&](const std::string& what) {
      if (object.origin.empty()) throw_file_error(object.mesh, what);
      throw Error(object.origin + ".stable_pose: " + what);
    };
    if (object.as_modelled && object.stable_pose != 0)
      refuse("stable pose " + std::to_string(object.stable_pose) +
             " given with as_modelled: the mesh rests either in a stable pose or as modelled");
    const render::StablePose most_probable = placed.stable_poses.front();
    const double best = most_probable.probability;
    std::erase_if(placed.stable_poses,
                  [](const auto& p) { return p.probability < kMinPoseProbability; });
    if (placed.stable_poses.empty()) {
      // Round objects have no face that holds often; rest them on the likeliest one anyway.
      placed.stable_poses = {most_probable};
      placed.warnings.push_back(object.mesh.string() +
                                ": no stable pose has p >= 0.01 (a round "
                                "object?); using the most probable one, p = " +
                                std::to_string(best) +
                                " (as_modelled, or --as-modelled, rests it as modelled)");
    }
    const int count = static_cast<int>(placed.stable_poses.size());
    if (object.stable_pose < 0 || object.stable_pose >= count)
      refuse("stable pose " + std::to_string(object.stable_pose) +
             " does not exist: " + object.mesh.string() + " has " + std::to_string(count) +
             " stable poses with p >= 0.01 (indices 0.." + std::to_string(count - 1) + ")");
    Eigen::Isometry3d on_table = Eigen::Isometry3d::Identity();
    on_table.translation() << object.offset.x(), object.offset.y(), 0.0;
    on_table.rotate(Eigen::AngleAxisd(object.rotation, Eigen::Vector3d::UnitZ()));
    render::SceneObject scene_object;
    scene_object.name = placed.name;
    scene_object.mesh = std::make_shared<const render::TriangleMesh>(std::move(loaded.mesh));
    scene_object.pose = on_table * placed.stable_poses[object.stable_pose].pose;
    scene_object.id = next_id++;
    built.scene.objects.push_back(std::move(scene_object));
    built.objects.push_back(std::move(placed));
  }
  return built;
}

SceneSpec read_scene_file(const fs::path& path) { return read_session_file(path).scene; }

void write_scene_file(const SceneSpec& spec, const fs::path& path) {
  SessionSpec session;
  session.scene = spec;
  write_file_atomically(path,
                        "# The scene graspscope built (read back with `score --scene`); lengths in "
                        "metres, angles in degrees.\n" +
                            session_yaml(session, true));
}

}  // namespace graspscope::sessions
