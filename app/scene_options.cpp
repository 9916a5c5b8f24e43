#include "scene_options.hpp"

#include "graspscope/core/error.hpp"

namespace graspscope::app {

void SceneOptions::apply_camera(sessions::CameraSpec& c) const {
  if (!intrinsics_file.empty()) c.intrinsics = render::read_intrinsics(intrinsics_file);
  camera->apply([&](sessions::OptionVisitor& v) { sessions::visit_camera(v, c); });
  c.intrinsics.validate("camera intrinsics");
}

sessions::CameraSpec SceneOptions::camera_spec() const {
  sessions::CameraSpec c;
  apply_camera(c);
  return c;
}

std::optional<render::RigidTransform> SceneOptions::camera_pose(
    const render::CameraIntrinsics& k) const {
  if (camera_pose_file.empty()) return std::nullopt;
  render::RigidTransform pose = render::read_transform(camera_pose_file);
  if (pose.from_frame != k.frame || pose.to_frame != "world") {
    throw_file_error(camera_pose_file, "the pose goes from '" + pose.from_frame + "' to '" +
                                           pose.to_frame + "'; expected from the camera frame '" +
                                           k.frame + "' to 'world' (T_camera_world)");
  }
  return pose;
}

sessions::SceneSpec SceneOptions::scene_spec(const std::string& mesh) const {
  sessions::ObjectSpec object;
  object.mesh = mesh;
  object.load.scale = scale;
  if (fit_size > 0) object.load.fit_size = fit_size;
  object.stable_pose = stable_pose;
  object.as_modelled = as_modelled;
  sessions::SceneSpec spec;
  spec.objects = {object};
  spec.table = !no_table;
  apply_camera(spec.camera);
  spec.camera.pose = camera_pose(spec.camera.intrinsics);
  return spec;
}

exporting::FrameFileOptions SceneOptions::frame_files() const {
  exporting::FrameFileOptions files;
  files.formats = exporting::RenderFormats::parse(formats);
  files.cloud_frame =
      cloud_frame == "camera" ? exporting::CloudFrame::kCamera : exporting::CloudFrame::kWorld;
  files.octree_resolution = octree_resolution;
  return files;
}

void add_scene_options(CLI::App& cmd, SceneOptions& o) {
  auto* scale =
      cmd.add_option("--scale", o.scale,
                     "Multiply the mesh coordinates by this factor (e.g. 0.001 for millimetres)")
          ->capture_default_str()
          ->check(CLI::PositiveNumber);
  cmd.add_option("--fit-size", o.fit_size,
                 "Scale the mesh so its largest extent is this many metres")
      ->check(CLI::PositiveNumber)
      ->excludes(scale);
  auto* stable_pose =
      cmd.add_option("--stable-pose", o.stable_pose,
                     "Index of the stable pose, 0 = the most probable (poses with p >= 0.01, by "
                     "probability)")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
  cmd.add_flag("--as-modelled", o.as_modelled,
               "Rest the mesh as modelled, its lowest point on the table, instead of in a stable "
               "pose (its stable poses are then not computed)")
      ->excludes(stable_pose);
  cmd.add_option(
      "--intrinsics", o.intrinsics_file,
      "Camera intrinsics, autolab_core .intr JSON (the camera flags override its values)");
  o.camera_pose_option =
      cmd.add_option("--camera-pose", o.camera_pose_file,
                     "Camera pose T_camera_world, autolab_core .tf (replaces the top-down camera)");
  // The session file's scene.camera keys; their defaults are gqcnn's Primesense camera.
  o.camera = std::make_shared<SchemaOptions>(
      cmd,
      std::map<std::string, std::string>{
          {"height", "--camera-height"}, {"image_width", "--width"}, {"image_height", "--height"}},
      "Camera: ");
  sessions::CameraSpec defaults;
  o.camera->declare([&](sessions::OptionVisitor& v) { sessions::visit_camera(v, defaults); });
  o.camera_height_option = o.camera->option("height");
  cmd.add_flag("--no-table", o.no_table, "Render the object alone, without the table plane");
  cmd.add_option("--formats", o.formats, exporting::RenderFormats::help())->capture_default_str();
  cmd.add_option("--cloud-frame", o.cloud_frame,
                 "Frame of cloud.pcd and cloud.ply: world or camera")
      ->capture_default_str()
      ->check(CLI::IsMember({"world", "camera"}));
  cmd.add_option("--octree-resolution", o.octree_resolution, "Leaf size of occupancy.bt, metres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

BackendOption::BackendOption(CLI::App& command)
    : options_(std::make_shared<SchemaOptions>(command, std::map<std::string, std::string>{},
                                               "Camera: ")) {
  render::RenderBackend defaults = sessions::CameraSpec{}.backend;
  options_->declare(
      [&](sessions::OptionVisitor& v) { sessions::visit_render_backend(v, defaults); });
}

void BackendOption::apply(sessions::CameraSpec& camera) const {
  options_->apply(
      [&](sessions::OptionVisitor& v) { sessions::visit_render_backend(v, camera.backend); });
}

nlohmann::json recorded_options(const CLI::App& command) {
  nlohmann::json options = nlohmann::json::object();
  for (const CLI::Option* option : command.get_options()) {
    const std::string& name = option->get_name();
    // --threads changes how fast, never what: the same work on any machine records the same.
    if (option->count() > 0 && name != "--help" && name != "--out" && name != "--json" &&
        name != "--threads")
      options[name] = option->as<std::string>();
  }
  return options;
}

}  // namespace graspscope::app
