// `score` as a library call: the grasps of a grasps.json scored by one scorer (analytic on the
// scene's meshes, a network on the depth crops, or a predictions file), returned as plain data;
// export writes them (qualities.json, qualities.png).
#pragma once

#include <cstdint>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "graspscope/render/depth_image_file.hpp"
#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/grasp_json.hpp"
#include "graspscope/sessions/grasp_scorer.hpp"
#include "graspscope/sessions/scorer_spec.hpp"

namespace graspscope::sessions {

struct ScoreSpec {
  ScorerSpec scorer;  // the analytic scorer's gripper is the grasp file's
  // Analytic: the scene the grasps were sampled on, a scene .yaml, or a mesh placed as
  // `sample MESH` places it by default; seen by the grasp file's camera.
  std::filesystem::path scene;
  // The depth image: the network's input, and the figure's background. Empty: depth.npy beside
  // the grasp file, which the network needs and the other scorers use when it is there.
  std::filesystem::path depth;
  double depth_scale = render::kUint16DepthScale;  // metres per unit of a uint16 depth image
  std::uint64_t seed = 0;  // grasp id i's perturbations come from RandomStream(seed).substream(i)
};

struct ScoreRun {
  GraspFile grasps;
  std::vector<GraspScore> scores;  // one per grasp, in the file's order
  int classes = 0;
  std::vector<std::string> object_names;  // the analytic scorer's objects
  std::filesystem::path depth_file;       // the depth image read, when one was
  cv::Mat depth;                          // H x W float32 metres; empty when none was read
};

// Error (exit 2) for a bad grasp file, scene, model, predictions file or depth image.
GRASPSCOPE_SESSIONS_API ScoreRun run_score(const std::filesystem::path& grasps_file,
                                           const ScoreSpec& spec);

}  // namespace graspscope::sessions
