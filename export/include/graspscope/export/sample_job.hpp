// `sample` output folders: a frame (rendered from a scene, or a given depth image), antipodal
// grasps with the sampler's per-stage diagnostics, a collision check for each (exact against the
// meshes when they are known, else against an OctoMap of the depth), grasps.json, the
// sampling-stages figure, the crop montage, and optionally a Dex-Net tensor dataset.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/core/manifest.hpp"
#include "graspscope/export/frame_files.hpp"
#include "graspscope/sessions/analytic_scorer.hpp"
#include "graspscope/sessions/antipodal_sampler.hpp"
#include "graspscope/sessions/gripper.hpp"
#include "graspscope/sessions/scene_spec.hpp"

namespace graspscope::exporting {

struct SampleJob {
  FrameFileOptions files;
  int num_grasps = 100;
  sessions::AntipodalSamplerOptions sampler;
  sessions::Gripper gripper;
  std::uint64_t seed = 0;
  std::optional<std::filesystem::path> dataset;  // a Dex-Net tensor dataset of the grasps
  // The dataset's metrics (meshes known): epsilon parameters and perturbations; the gripper is
  // the job's.
  sessions::AnalyticScorerOptions metric;
  bool use_mask = true;  // with meshes: sample only on the objects' mask
};

struct SampleSummary {
  std::size_t grasps = 0;
  std::size_t in_collision = 0;
  std::string collision_check;
  nlohmann::json diagnostics;
  std::vector<std::string> warnings;
  nlohmann::json to_json() const;
};

// Builds the scene, renders it from its camera and samples it; writes the scene as scene.yaml.
SampleSummary run_sample_job(const sessions::SceneSpec& spec, const SampleJob& job,
                             const std::filesystem::path& out, Manifest& manifest);

// Samples a given depth image (H x W float32 metres) seen by a camera with no meshes known.
SampleSummary run_sample_job(const cv::Mat& depth, const render::CameraIntrinsics& intrinsics,
                             const render::RigidTransform& camera_pose, const SampleJob& job,
                             const std::filesystem::path& out, Manifest& manifest);

}  // namespace graspscope::exporting
