// `render` and `demo` output folders: the frames of sessions::render_views (one view, or N
// randomised viewsphere views, with depth noise when asked) written as the chosen files, with
// frames.json, scene.json and a manifest.json.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graspscope/core/manifest.hpp"
#include "graspscope/export/export.hpp"
#include "graspscope/export/frame_files.hpp"
#include "graspscope/sessions/render_run.hpp"
#include "graspscope/sessions/scene_spec.hpp"

// The export room's namespace is `exporting`: `export` is a C++ keyword.
namespace graspscope::exporting {

struct RenderJob {
  FrameFileOptions files;
  sessions::RenderSpec spec;  // N views go into views/NNNNN/; the request follows the formats
};

struct GRASPSCOPE_EXPORT_API RenderSummary {
  std::string renderer;
  int frames = 0;
  double seconds = 0.0;
  std::vector<std::string> warnings;
  std::vector<std::string> stable_poses_reused;  // objects whose poses were known, not computed
  nlohmann::json to_json() const;
};

// Writes into out (created if missing); every file atomically; manifest.json last.
GRASPSCOPE_EXPORT_API RenderSummary run_render_job(const sessions::BuiltScene& built,
                                                   const RenderJob& job,
                                                   const std::filesystem::path& out,
                                                   Manifest& manifest);

}  // namespace graspscope::exporting
