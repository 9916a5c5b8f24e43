#include "scene_options.hpp"

#include "graspscope/core/error.hpp"

namespace graspscope::app {

render::CameraIntrinsics SceneOptions::intrinsics() const {
  render::CameraIntrinsics k;
  if (!intrinsics_file.empty()) k = render::read_intrinsics(intrinsics_file);
  if (width) k.width = *width;
  if (height) k.height = *height;
  if (fx) k.fx = *fx;
  if (fy) k.fy = *fy;
  if (cx) k.cx = *cx;
  if (cy) k.cy = *cy;
  k.validate("camera intrinsics");
  return k;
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
  sessions::SceneSpec spec;
  spec.objects = {object};
  spec.table = !no_table;
  spec.camera.intrinsics = intrinsics();
  spec.camera.height = camera_height;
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
  cmd.add_option(
         "--stable-pose", o.stable_pose,
         "Index of the stable pose, 0 = the most probable (poses with p >= 0.01, by probability)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  o.camera_height_option = cmd.add_option("--camera-height", o.camera_height,
                                          "Height of the top-down camera above the table, metres")
                               ->capture_default_str()
                               ->check(CLI::PositiveNumber);
  cmd.add_option(
      "--intrinsics", o.intrinsics_file,
      "Camera intrinsics, autolab_core .intr JSON (the flags below override its values)");
  o.camera_pose_option =
      cmd.add_option("--camera-pose", o.camera_pose_file,
                     "Camera pose T_camera_world, autolab_core .tf (replaces the top-down camera)");
  cmd.add_option("--width", o.width, "Image width, pixels [640]");
  cmd.add_option("--height", o.height, "Image height, pixels [480]");
  cmd.add_option("--fx", o.fx, "Focal length x, pixels [525]");
  cmd.add_option("--fy", o.fy, "Focal length y, pixels [525]");
  cmd.add_option("--cx", o.cx, "Optical centre x, pixels [319.5]");
  cmd.add_option("--cy", o.cy, "Optical centre y, pixels [239.5]");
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

nlohmann::json recorded_options(const CLI::App& command) {
  nlohmann::json options = nlohmann::json::object();
  for (const CLI::Option* option : command.get_options()) {
    const std::string& name = option->get_name();
    if (option->count() > 0 && name != "--help" && name != "--out" && name != "--json")
      options[name] = option->as<std::string>();
  }
  return options;
}

}  // namespace graspscope::app
