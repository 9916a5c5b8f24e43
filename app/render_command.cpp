// graspscope render MESH --out DIR: one mesh in a stable pose on a table, seen from above (or from
// N randomised viewsphere views), written as depth, colour, mask, camera, cloud and occupancy.
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/export/render_job.hpp"
#include "graspscope/export/scene_json.hpp"
#include "scene_options.hpp"
#include "shared_options.hpp"

namespace graspscope::app {
namespace {

struct RenderOptions {
  std::string mesh;
  std::string out;
  SceneOptions scene;
  bool noise = false;
  std::uint64_t seed = 0;
  int views = 0;
  bool force = false;
  bool json = false;
};

// About 20 bytes a pixel a view (depth.npy 4, mask.npy 1, cloud.pcd 12, the PNGs), measured on
// the 640 x 480 default; refused beyond kMaxOutputBytes unless --force.
constexpr double kBytesPerPixelView = 20.0;
constexpr double kMaxOutputBytes = 10.0 * (1ull << 30);

void check_output_size(const RenderOptions& o, const sessions::BuiltScene& built) {
  const render::CameraIntrinsics& k = built.scene.intrinsics;
  const double bytes =
      std::max(o.views, 1) * static_cast<double>(k.width) * k.height * kBytesPerPixelView;
  if (bytes > kMaxOutputBytes && !o.force) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "--views %d of %d x %d pixels would write about %.1f GB into --out; give "
                  "--force to write them anyway",
                  o.views, k.width, k.height, bytes / 1e9);
    throw Error(text);
  }
}

// The stable poses that a render into out computed before (its scene.json), to reuse: most of a
// process's setup at 100k triangles. A scene.json that cannot be read is a warning, and the
// poses are computed again.
sessions::KnownStablePoses earlier_stable_poses(const std::filesystem::path& out,
                                                std::vector<std::string>& warnings) {
  const std::filesystem::path file = out / "scene.json";
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) return {};
  try {
    return exporting::read_known_stable_poses(file);
  } catch (const Error& e) {
    warnings.push_back(std::string(e.what()) + " (its stable poses are computed again)");
    return {};
  }
}

int run(const RenderOptions& o, const CLI::App& command) {
  exporting::RenderJob job;
  job.files = o.scene.frame_files();
  job.spec.views = o.views;
  job.spec.seed = o.seed;
  job.spec.request.table = !o.scene.no_table;
  if (o.noise) job.spec.noise = render::DepthNoise{};

  // Everything that can be wrong with the input fails here, before the first file is written.
  std::vector<std::string> warnings;
  const sessions::KnownStablePoses known = earlier_stable_poses(o.out, warnings);
  const sessions::BuiltScene built = sessions::build_scene(o.scene.scene_spec(o.mesh), known);
  check_output_size(o, built);
  Manifest manifest("render", recorded_options(command), o.seed);
  auto summary = exporting::run_render_job(built, job, o.out, manifest);
  summary.warnings.insert(summary.warnings.begin(), warnings.begin(), warnings.end());
  if (o.json) {
    nlohmann::json report = summary.to_json();
    report["out"] = o.out;
    report["artifacts"] = manifest.artifacts().size();
    std::cout << report.dump(2) << "\n";
  } else {
    for (const auto& w : summary.warnings) std::cerr << "graspscope: warning: " << w << "\n";
    std::cerr << "graspscope: rendered " << summary.frames << " view(s) of " << o.mesh << " into "
              << o.out << " (" << manifest.artifacts().size() << " files, manifest.json)";
    if (!summary.stable_poses_reused.empty())  // delete scene.json to compute them again
      std::cerr << "; the stable poses of the same mesh reused from its scene.json";
    std::cerr << "\n";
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
      "manifest.json into --out. Where --out holds a scene.json of the same mesh (by its hash), "
      "its stable poses are reused instead of computed again.");
  cmd->add_option("mesh", options->mesh,
                  "Mesh file: any format assimp reads (OBJ, STL, PLY, OFF, DAE, glTF, ...)")
      ->required();
  add_out_option(*cmd, options->out);
  add_scene_options(*cmd, options->scene);
  cmd->add_flag(
      "--noise", options->noise,
      "Add Dex-Net 2.0 depth noise: Gamma(1000, 0.001) per image times depth, plus with "
      "probability 0.5 Gaussian-process noise (sigma 0.005 m on an H/4 x W/4 grid, bicubic)");
  add_seed_option(*cmd, options->seed, "Seed of every random choice (views, noise)");
  cmd->add_option(
         "--views", options->views,
         "Render N randomised viewsphere views (radius 0.65-0.75 m, elevation 0.1-5 deg, any "
         "azimuth and roll, looked-at point within 0.1 m) into --out/views/NNNNN/; 0 = the "
         "one top-down (or --camera-pose) view")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000))
      ->excludes(options->scene.camera_height_option)
      ->excludes(options->scene.camera_pose_option);
  cmd->add_flag("--force", options->force,
                "Write the views even when they would fill more than 10 GiB (refused otherwise, "
                "with the estimate)");
  add_json_flag(*cmd, options->json);
  cmd->callback(
      [options, cmd, &action] { action = [options, cmd] { return run(*options, *cmd); }; });
}

}  // namespace graspscope::app
