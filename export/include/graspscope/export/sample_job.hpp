// `sample` output folders: the frame files, grasps.json (the grasps with their collisions and the
// sampler's per-stage diagnostics), the sampling-stages figure, the crop montage, and optionally a
// Dex-Net tensor dataset, from sessions::run_sample.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/core/manifest.hpp"
#include "graspscope/export/export.hpp"
#include "graspscope/export/frame_files.hpp"
#include "graspscope/sessions/sample_run.hpp"

namespace graspscope::exporting {

struct SampleJob {
  sessions::SampleSpec spec;  // its octree resolution is the frame files'
  FrameFileOptions files;
  std::optional<std::filesystem::path> dataset;  // a Dex-Net tensor dataset of the grasps
};

struct GRASPSCOPE_EXPORT_API SampleSummary {
  std::size_t grasps = 0;
  std::size_t in_collision = 0;
  std::string collision_check;
  std::string unknown_space;  // an occupancy check's unseen space: "occupied" or "free"
  nlohmann::json diagnostics;
  std::vector<std::string> warnings;
  nlohmann::json to_json() const;
};

// Builds the scene, renders it from its camera and samples it; writes the scene as scene.yaml.
GRASPSCOPE_EXPORT_API SampleSummary run_sample_job(const sessions::SceneSpec& scene,
                                                   const SampleJob& job,
                                                   const std::filesystem::path& out,
                                                   Manifest& manifest);

// Samples a given depth image (H x W float32 metres) seen by a camera with no meshes known, on
// its segmentation mask (H x W uint16, non-zero = object) when one is given.
GRASPSCOPE_EXPORT_API SampleSummary run_sample_job(
    const cv::Mat& depth, const render::CameraIntrinsics& intrinsics,
    const render::RigidTransform& camera_pose, const SampleJob& job,
    const std::filesystem::path& out, Manifest& manifest, const cv::Mat& mask = cv::Mat());

}  // namespace graspscope::exporting
