// graspscope render MESH --out DIR: one mesh in a stable pose on a table, seen from above (or from
// N randomised viewsphere views), written as depth, colour, mask, camera, cloud and occupancy.
#include <cmath>
#include <iostream>
#include <numbers>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/export/render_job.hpp"
#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/render/rigid_transform.hpp"

namespace graspscope::app {
namespace {

struct RenderOptions {
  std::string mesh;
  std::string out;
  double scale = 1.0;
  double fit_size = 0.0;
  int stable_pose = 0;
  double camera_height = 0.7;
  std::string intrinsics_file, camera_pose_file;
  std::optional<int> width, height;
  std::optional<double> fx, fy, cx, cy;
  bool noise = false;
  std::uint64_t seed = 0;
  bool no_table = false;
  int views = 0;
  std::string formats = "default";
  std::string cloud_frame = "world";
  double octree_resolution = 0.005;
  bool json = false;
};

int run(const RenderOptions& o, const CLI::App& command) {
  sessions::ObjectSpec object;
  object.mesh = o.mesh;
  object.load.scale = o.scale;
  if (o.fit_size > 0) object.load.fit_size = o.fit_size;
  object.stable_pose = o.stable_pose;

  sessions::SceneSpec spec;
  spec.objects = {object};
  spec.table = !o.no_table;
  render::CameraIntrinsics& k = spec.camera.intrinsics;
  if (!o.intrinsics_file.empty()) k = render::read_intrinsics(o.intrinsics_file);
  if (o.width) k.width = *o.width;
  if (o.height) k.height = *o.height;
  if (o.fx) k.fx = *o.fx;
  if (o.fy) k.fy = *o.fy;
  if (o.cx) k.cx = *o.cx;
  if (o.cy) k.cy = *o.cy;
  k.validate("camera intrinsics");
  spec.camera.height = o.camera_height;
  if (!o.camera_pose_file.empty()) {
    spec.camera.pose = render::read_transform(o.camera_pose_file);
    if (spec.camera.pose->from_frame != k.frame || spec.camera.pose->to_frame != "world") {
      throw_file_error(o.camera_pose_file, "the pose goes from '" + spec.camera.pose->from_frame +
                                               "' to '" + spec.camera.pose->to_frame +
                                               "'; expected from the camera frame '" + k.frame +
                                               "' to 'world' (T_camera_world)");
    }
  }

  exporting::RenderJob job;
  job.files.formats = exporting::RenderFormats::parse(o.formats);
  job.views = o.views;
  job.seed = o.seed;
  job.table = !o.no_table;
  if (o.noise) job.noise = render::DepthNoise{};
  job.files.cloud_frame =
      o.cloud_frame == "camera" ? exporting::CloudFrame::kCamera : exporting::CloudFrame::kWorld;
  job.files.octree_resolution = o.octree_resolution;

  // Everything that can be wrong with the input fails here, before the first file is written.
  const sessions::BuiltScene built = sessions::build_scene(spec);

  nlohmann::json options;
  for (const CLI::Option* option : command.get_options()) {
    // The output folder is not recorded: the same run gives the same manifest wherever it goes.
    // Nor is --json, which changes only what goes to stdout.
    if (option->count() > 0 && option->get_name() != "--help" && option->get_name() != "--out" &&
        option->get_name() != "--json")
      options[option->get_name()] = option->as<std::string>();
  }
  Manifest manifest("render", options, o.seed);
  const auto summary = exporting::run_render_job(built, job, o.out, manifest);
  if (o.json) {
    nlohmann::json report = summary.to_json();
    report["out"] = o.out;
    report["artifacts"] = manifest.artifacts().size();
    std::cout << report.dump(2) << "\n";
  } else {
    for (const auto& w : summary.warnings) std::cerr << "graspscope: warning: " << w << "\n";
    std::cerr << "graspscope: rendered " << summary.frames << " view(s) of " << o.mesh << " into "
              << o.out << " (" << manifest.artifacts().size() << " files, manifest.json)\n";
  }
  return 0;
}

}  // namespace

void add_render_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render MESH off-screen in its most probable stable pose on a table, centred at the origin, "
      "seen straight down from 0.7 m by a 640 x 480 camera (fx = fy = 525, cx = 319.5, cy = 239.5, "
      "gqcnn's Primesense default). Writes depth.npy (float32 metres), depth.png, color.png, "
      "mask.npy, mask.png, camera.intr, camera.tf, cloud.pcd, occupancy.bt, scene.json and "
      "manifest.json into --out.");
  cmd->add_option("mesh", options->mesh,
                  "Mesh file: any format assimp reads (OBJ, STL, PLY, OFF, DAE, glTF, ...)")
      ->required();
  cmd->add_option("--out", options->out, "Output folder (created if missing)")->required();
  auto* scale =
      cmd->add_option("--scale", options->scale,
                      "Multiply the mesh coordinates by this factor (e.g. 0.001 for millimetres)")
          ->capture_default_str()
          ->check(CLI::PositiveNumber);
  cmd->add_option("--fit-size", options->fit_size,
                  "Scale the mesh so its largest extent is this many metres")
      ->check(CLI::PositiveNumber)
      ->excludes(scale);
  cmd->add_option(
         "--stable-pose", options->stable_pose,
         "Index of the stable pose, 0 = the most probable (poses with p >= 0.01, by probability)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  auto* height = cmd->add_option("--camera-height", options->camera_height,
                                 "Height of the top-down camera above the table, metres")
                     ->capture_default_str()
                     ->check(CLI::PositiveNumber);
  cmd->add_option(
      "--intrinsics", options->intrinsics_file,
      "Camera intrinsics, autolab_core .intr JSON (the flags below override its values)");
  auto* pose = cmd->add_option(
      "--camera-pose", options->camera_pose_file,
      "Camera pose T_camera_world, autolab_core .tf (replaces the top-down camera)");
  cmd->add_option("--width", options->width, "Image width, pixels [640]");
  cmd->add_option("--height", options->height, "Image height, pixels [480]");
  cmd->add_option("--fx", options->fx, "Focal length x, pixels [525]");
  cmd->add_option("--fy", options->fy, "Focal length y, pixels [525]");
  cmd->add_option("--cx", options->cx, "Optical centre x, pixels [319.5]");
  cmd->add_option("--cy", options->cy, "Optical centre y, pixels [239.5]");
  cmd->add_flag(
      "--noise", options->noise,
      "Add Dex-Net 2.0 depth noise: Gamma(1000, 0.001) per image times depth, plus with "
      "probability 0.5 Gaussian-process noise (sigma 0.005 m on an H/4 x W/4 grid, bicubic)");
  cmd->add_option("--seed", options->seed, "Seed of every random choice (views, noise)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-table", options->no_table,
                "Render the object alone, without the table plane");
  cmd->add_option(
         "--views", options->views,
         "Render N randomised viewsphere views (radius 0.65-0.75 m, elevation 0.1-5 deg, any "
         "azimuth and roll, looked-at point within 0.1 m) into --out/views/NNNNN/; 0 = the "
         "one top-down (or --camera-pose) view")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000))
      ->excludes(height)
      ->excludes(pose);
  cmd->add_option("--formats", options->formats, exporting::RenderFormats::help())
      ->capture_default_str();
  cmd->add_option("--cloud-frame", options->cloud_frame,
                  "Frame of cloud.pcd and cloud.ply: world or camera")
      ->capture_default_str()
      ->check(CLI::IsMember({"world", "camera"}));
  cmd->add_option("--octree-resolution", options->octree_resolution,
                  "Leaf size of occupancy.bt, metres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", options->json, "Print a machine-readable summary on stdout");
  cmd->callback(
      [options, cmd, &action] { action = [options, cmd] { return run(*options, *cmd); }; });
}

}  // namespace graspscope::app
