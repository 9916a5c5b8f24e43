// A session output folder read back (results.json and the files it names) for redrawing its
// figures without recomputing: the depth image, the camera, the gripper, every CEM iteration's
// candidates, the seeds with the sampler's edges, and the grasp function's grids.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>

#include "graspscope/export/export.hpp"
#include "graspscope/sessions/antipodal_sampler.hpp"
#include "graspscope/sessions/cem.hpp"
#include "graspscope/sessions/grasp_function.hpp"
#include "graspscope/sessions/gripper.hpp"

namespace graspscope::exporting {

struct SavedSession {
  std::filesystem::path folder;
  nlohmann::json results;
  cv::Mat depth;  // H x W float32 metres
  cv::Mat color;  // H x W 8-bit BGR, when the folder has the colour image
  render::CameraIntrinsics intrinsics;
  sessions::Gripper gripper;
  sessions::CemResult cem;  // candidates, flags and the best; the mixtures stay in `results`
  std::string scorer_name;
  // The session's second scorer through the CEM, when it compared two.
  std::optional<std::pair<std::string, sessions::CemResult>> comparison;
  sessions::AntipodalSample sample;  // the seeds, with the edges when they were saved
  std::optional<sessions::GraspFunction> grasp_function;
};

// Error naming the file (and the key) when it is not a graspscope.results/1 file or a file it
// names is missing or of the wrong shape.
GRASPSCOPE_EXPORT_API SavedSession read_saved_session(const std::filesystem::path& results_json);

}  // namespace graspscope::exporting
