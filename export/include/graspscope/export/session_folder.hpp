// A session's output folder: the frame files, session.yaml (the session as run), results.json,
// the grasp function's grids as .npy, every figure of the session (PNG, and SVG/PDF copies as the
// session's outputs ask), report.html, timings.json and manifest.json.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "graspscope/core/manifest.hpp"
#include "graspscope/export/export.hpp"
#include "graspscope/sessions/session_engine.hpp"

namespace graspscope::exporting {

struct SessionFolder {
  std::filesystem::path results;               // results.json
  std::filesystem::path report;                // report.html
  std::vector<sessions::StageTiming> timings;  // the engine's stages, then figures and report
};

// results.timings are the engine's; writing adds its own stages to timings.json.
GRASPSCOPE_EXPORT_API SessionFolder write_session_folder(const sessions::SessionResults& results,
                                                         const std::filesystem::path& out,
                                                         Manifest& manifest);

}  // namespace graspscope::exporting
