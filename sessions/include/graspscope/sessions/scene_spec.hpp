// A scene as a user describes it (objects by mesh file, stable-pose index, in-plane rotation and
// offset; the table; the camera) and its construction into a render::Scene. Read from the
// `scene:` section of a YAML file; this is the scene part of a session file.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/render/mass_properties.hpp"
#include "graspscope/render/mesh_io.hpp"
#include "graspscope/render/renderer.hpp"
#include "graspscope/render/scene.hpp"
#include "graspscope/render/stable_poses.hpp"
#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

// Objects are taken as uniform solids of this density (kg/m^3, about that of water and many
// household plastics) for their mass and inertia.
constexpr double kObjectDensity = 1000.0;

struct ObjectSpec {
  std::string name;
  std::filesystem::path mesh;
  render::MeshLoadOptions load;
  int stable_pose = 0;       // index into the poses sorted by probability
  bool as_modelled = false;  // rest as modelled, lowest point down: no stable poses computed
  double rotation = 0.0;     // radians about the table normal
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  // metres on the table
  // Where the object was described ("scene.yaml:7: scene.objects[1]"), for errors found later;
  // empty when it came from the command line.
  std::string origin;
};

struct CameraSpec {
  render::CameraIntrinsics intrinsics = render::primesense_intrinsics();
  double height = 0.7;                         // metres, straight down, when no pose is given
  std::optional<render::RigidTransform> pose;  // camera -> world
  render::RenderBackend backend = render::RenderBackend::kAuto;  // what makes its images
};

struct SceneSpec {
  std::vector<ObjectSpec> objects;
  bool table = true;
  CameraSpec camera;
};

struct PlacedObject {
  std::string name;
  std::filesystem::path mesh;
  render::MassProperties mass;
  std::vector<render::StablePose> stable_poses;  // the modelled pose alone when as_modelled
  std::string stable_pose_key;                   // render::stable_pose_key of the mesh loaded
  bool stable_poses_known = false;               // reused, not computed (build_scene's known)
  int stable_pose = 0;
  bool as_modelled = false;
  std::size_t vertex_count = 0, triangle_count = 0;
  std::vector<std::string> warnings;
};

struct BuiltScene {
  render::Scene scene;
  std::vector<PlacedObject> objects;
  render::RenderBackend backend = render::RenderBackend::kAuto;  // the camera's
};

// Stable poses computed before (a scene.json in the output folder), by their mesh's
// render::stable_pose_key: the poses with p >= 0.01 that a PlacedObject holds.
using KnownStablePoses = std::map<std::string, std::vector<render::StablePose>>;

// Loads every mesh, computes its mass properties and stable poses (or takes them from known,
// under the mesh's key) and places it; Error naming the mesh file (or the object's place in the
// scene file) when it cannot be analysed or its stable-pose index does not exist.
GRASPSCOPE_SESSIONS_API BuiltScene build_scene(const SceneSpec& spec,
                                               const KnownStablePoses& known = {});

// Reads the `scene:` section of a session file (session_spec.hpp); paths are relative to the
// file's folder. Errors name the file, line and key.
GRASPSCOPE_SESSIONS_API SceneSpec read_scene_file(const std::filesystem::path& path);
// Writes spec as such a file, mesh paths made absolute (the camera pose, if any, is left out:
// the files beside it carry it).
GRASPSCOPE_SESSIONS_API void write_scene_file(const SceneSpec& spec,
                                              const std::filesystem::path& path);

}  // namespace graspscope::sessions
