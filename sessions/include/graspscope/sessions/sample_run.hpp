// `sample` as a library call: antipodal grasps on a frame (rendered from a scene, or a given depth
// image), each checked for collision (exactly against the meshes when the scene has them, else
// against an OctoMap of the depth), its aligned crop, and, when asked, its Dex-Net datapoint with
// the analytic metrics where meshes are known. Plain data; export writes it.
#pragma once

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/render/renderer.hpp"
#include "graspscope/sessions/analytic_scorer.hpp"
#include "graspscope/sessions/antipodal_sampler.hpp"
#include "graspscope/sessions/grasp_collision.hpp"
#include "graspscope/sessions/grasp_crop.hpp"
#include "graspscope/sessions/grasp_json.hpp"
#include "graspscope/sessions/gripper.hpp"
#include "graspscope/sessions/scene_spec.hpp"
#include "graspscope/sessions/tensor_dataset.hpp"
#include "graspscope/sessions/uniform_sampler.hpp"

namespace graspscope::sessions {

struct GRASPSCOPE_SESSIONS_API SampleSpec {
  int num_grasps = 100;  // antipodal, or uniform at random centres: how many
  SamplerKind kind = SamplerKind::kAntipodal;
  AntipodalSamplerOptions sampler;  // the opening is the gripper's
  UniformSamplerOptions uniform;
  Gripper gripper;
  std::uint64_t seed = 0;
  bool use_mask = true;              // with meshes: sample only on the objects' mask
  double octree_resolution = 0.005;  // metres: the occupancy map that checks a depth image's grasps
  // Depth image input: space the camera did not see (behind surfaces, under pixels without a
  // return) collides, as a careful check assumes; false: it is free.
  bool unknown_occupied = true;
  bool datapoints = false;       // make each grasp's Dex-Net datapoint
  AnalyticScorerOptions metric;  // their metrics, meshes known; the gripper is the spec's
  void validate() const;         // Error naming the option out of range
};

struct GRASPSCOPE_SESSIONS_API SampleRun {
  BuiltScene built;  // the scene sampled; for a depth image, its camera alone
  render::Frame frame;
  Gripper gripper;
  AntipodalSample sample;  // grasps; from the antipodal sampler also edges and stage counts
  std::optional<UniformSample> uniform;  // from the uniform sampler: on the objects or not
  CollisionCheck collision_check = CollisionCheck::kMesh;
  bool unknown_occupied = true;    // of an occupancy check
  std::vector<bool> in_collision;  // per grasp
  std::vector<GraspCrop> crops;    // per grasp: the aligned 32 x 32 crop, with the mask's
  // Per grasp when asked; their metrics are "ferrari_canny" and "robust_ferrari_canny" when the
  // scene has meshes, none for a depth image.
  std::vector<GraspDatapoint> datapoints;
  std::vector<std::string> metric_names;
  std::vector<std::string> warnings;
  // The grasps as grasps.json stores them, with their collisions and the diagnostics.
  GraspFile grasp_file() const;
};

// Builds the scene, renders it from its camera and samples it. Error for a bad scene or spec.
GRASPSCOPE_SESSIONS_API SampleRun run_sample(const SceneSpec& scene, const SampleSpec& spec);

// Samples a given depth image (H x W float32 metres, 0 = no return) seen by a camera, with no
// meshes known; with a segmentation mask (H x W uint16, non-zero = object), on it only.
GRASPSCOPE_SESSIONS_API SampleRun run_sample(const cv::Mat& depth,
                                             const render::CameraIntrinsics& intrinsics,
                                             const render::RigidTransform& camera_pose,
                                             const SampleSpec& spec,
                                             const cv::Mat& mask = cv::Mat());

}  // namespace graspscope::sessions
