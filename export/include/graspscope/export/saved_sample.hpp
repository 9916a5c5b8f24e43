// A `sample` output folder read back for redrawing its sampling figure without sampling again:
// grasps.json (the grasps, camera, gripper, collisions, diagnostics), depth.npy and the sampler's
// edge points (sampler_edges.npy) beside it.
#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>

#include "graspscope/export/export.hpp"
#include "graspscope/sessions/antipodal_sampler.hpp"
#include "graspscope/sessions/grasp_json.hpp"

namespace graspscope::exporting {

struct SavedSample {
  std::filesystem::path folder;
  sessions::GraspFile grasps;
  cv::Mat depth;                     // H x W float32 metres
  sessions::AntipodalSample sample;  // the grasps, the edges and the edge-pixel count
};

// Whether path is a JSON file of schema graspscope.grasps/1 (Error naming it when it is no JSON).
GRASPSCOPE_EXPORT_API bool is_grasps_file(const std::filesystem::path& path);

// Error naming the file (and what is missing) when grasps.json is not a graspscope.grasps/1
// file, is the uniform sampler's (no stages), or depth.npy or sampler_edges.npy beside it is
// missing (a folder from before `sample` wrote the edges) or of the wrong shape.
GRASPSCOPE_EXPORT_API SavedSample read_saved_sample(const std::filesystem::path& grasps_json);

}  // namespace graspscope::exporting
