// The options that `render` and `sample` share: how a mesh becomes a scene (units, stable pose,
// table), the camera (intrinsics, pose, renderer back end), and which frame files to write.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "graspscope/export/frame_files.hpp"
#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/render/rigid_transform.hpp"
#include "graspscope/sessions/scene_spec.hpp"
#include "schema_options.hpp"

namespace graspscope::app {

struct SceneOptions {
  double scale = 1.0;
  double fit_size = 0.0;
  int stable_pose = 0;
  bool as_modelled = false;
  std::string intrinsics_file, camera_pose_file;
  std::shared_ptr<SchemaOptions> camera;  // the height and intrinsics flags
  bool no_table = false;
  std::string formats = "default";
  std::string cloud_frame = "world";
  double octree_resolution = 0.005;
  // For commands whose own options exclude a fixed camera (--views).
  CLI::Option* camera_height_option = nullptr;
  CLI::Option* camera_pose_option = nullptr;

  // The camera flags given, applied to camera: the --intrinsics file, then each flag; validated.
  void apply_camera(sessions::CameraSpec& camera) const;
  sessions::CameraSpec camera_spec() const;  // the default camera with the file and flags applied
  // The pose file, checked to go from the intrinsics' frame to the world.
  std::optional<render::RigidTransform> camera_pose(const render::CameraIntrinsics& k) const;
  sessions::SceneSpec scene_spec(const std::string& mesh) const;  // one object on the table
  exporting::FrameFileOptions frame_files() const;
};

void add_scene_options(CLI::App& command, SceneOptions& options);

// --backend of the commands that run a session file (run, demo), by the rule of the file's
// scene.camera.backend key: when given, it replaces the file's.
class BackendOption {
 public:
  explicit BackendOption(CLI::App& command);
  void apply(sessions::CameraSpec& camera) const;

 private:
  std::shared_ptr<SchemaOptions> options_;
};

// The options given on the command line, for manifest.json: all but --out (so a run's manifest is
// the same wherever it goes), --json (stdout only), --threads (the results do not depend on it)
// and --help.
nlohmann::json recorded_options(const CLI::App& command);

}  // namespace graspscope::app
