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
#include "graspscope/export/frame_files.hpp"
#include "graspscope/render/depth_noise.hpp"
#include "graspscope/render/viewsphere.hpp"
#include "graspscope/sessions/scene_spec.hpp"

// The export room's namespace is `exporting`: `export` is a C++ keyword.
namespace graspscope::exporting {

struct RenderJob {
  FrameFileOptions files;
  int views = 0;  // 0: the scene's own camera; N: N viewsphere views into views/NNNNN/
  render::ViewsphereRanges view_ranges;
  std::optional<render::DepthNoise> noise;
  std::uint64_t seed = 0;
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
