// `render` and `demo` output folders: renders a built scene (one view, or N randomised viewsphere
// views), applies depth noise when asked, and writes the chosen files with a manifest.json.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/core/manifest.hpp"
#include "graspscope/render/depth_noise.hpp"
#include "graspscope/render/viewsphere.hpp"
#include "graspscope/sessions/scene_spec.hpp"

// The export room's namespace is `exporting`: `export` is a C++ keyword.
namespace graspscope::exporting {

// Which files each view writes.
struct RenderFormats {
  bool depth_npy = true;   // depth.npy, float32 H x W metres
  bool depth_png = true;   // depth.png, colour-mapped with a colour bar
  bool color = true;       // color.png
  bool mask = true;        // mask.npy (uint16 ids) and mask.png
  bool camera = true;      // camera.intr and camera.tf
  bool cloud = true;       // cloud.pcd
  bool occupancy = true;   // occupancy.bt
  bool scene = true;       // scene.json: objects, mass properties, stable poses, camera
  bool cloud_ply = false;  // cloud.ply (the same points as cloud.pcd)

  // "default" (all but ply), "all", or a comma-separated list of npy, png, color, mask, camera,
  // cloud, ply, occupancy, scene.
  static RenderFormats parse(const std::string& list);
  static RenderFormats none();
  static const char* help();
};

enum class CloudFrame { kCamera, kWorld };

struct RenderJob {
  RenderFormats formats;
  int views = 0;  // 0: the scene's own camera; N: N viewsphere views into views/NNNNN/
  render::ViewsphereRanges view_ranges;
  std::optional<render::DepthNoise> noise;
  std::uint64_t seed = 0;
  CloudFrame cloud_frame = CloudFrame::kWorld;
  double octree_resolution = 0.005;  // metres
  bool table = true;
  bool progress = true;  // on a terminal only
};

struct RenderSummary {
  std::string renderer;
  int frames = 0;
  double seconds = 0.0;
  std::vector<std::string> warnings;
  nlohmann::json to_json() const;
};

// Writes into out (created if missing); every file atomically; manifest.json last.
RenderSummary run_render_job(const sessions::BuiltScene& built, const RenderJob& job,
                             const std::filesystem::path& out, Manifest& manifest);

}  // namespace graspscope::exporting
