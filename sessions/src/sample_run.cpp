#include "graspscope/sessions/sample_run.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <optional>

#include "graspscope/core/error.hpp"
#include "graspscope/render/flying_pixels.hpp"
#include "graspscope/render/occupancy_map.hpp"
#include "graspscope/render/point_cloud.hpp"

namespace graspscope::sessions {
namespace {

// The object id under a pixel of the mask (0 off every object).
std::uint16_t object_at(const cv::Mat& mask, const Eigen::Vector2d& pixel) {
  if (mask.empty()) return 0;
  const int r = std::clamp(static_cast<int>(std::lround(pixel.y())), 0, mask.rows - 1);
  const int c = std::clamp(static_cast<int>(std::lround(pixel.x())), 0, mask.cols - 1);
  return mask.at<std::uint16_t>(r, c);
}

void check_collisions(SampleRun& run, const SampleSpec& spec) {
  const render::Scene& scene = run.built.scene;
  const render::CameraIntrinsics& k = scene.intrinsics;
  // Exactly against the meshes when the scene has them, else against the depth's occupancy.
  std::optional<render::OccupancyMap> occupancy;
  if (scene.objects.empty()) {
    // A real sensor's mixed pixels at depth steps float in free space: obstacles that are not.
    cv::Mat depth = run.frame.depth.clone();
    if (const std::size_t flying = render::remove_flying_pixels(depth); flying > 0)
      run.warnings.push_back(std::to_string(flying) +
                             " flying pixels (depths between the two sides of a step) left out "
                             "of the occupancy map that checks collisions");
    const auto points =
        render::transform_points(render::deproject_depth(depth, k), scene.camera_pose);
    occupancy.emplace(points, scene.camera_pose.translation.cast<float>(), spec.octree_resolution);
  }
  run.collision_check = occupancy ? CollisionCheck::kOccupancy : CollisionCheck::kMesh;
  run.unknown_occupied = spec.unknown_occupied;
  for (const Grasp2D& g : run.sample.grasps) {
    const CollisionResult result = occupancy
                                       ? check_collision(g, k, scene.camera_pose, spec.gripper,
                                                         *occupancy, spec.unknown_occupied)
                                       : check_collision(g, scene, spec.gripper);
    run.in_collision.push_back(result.in_collision);
  }
}

// Each grasp's crop and, when asked, its datapoint; with meshes known, datapoints carry Dex-Net's
// metrics from the analytic scorer.
void crop_grasps(SampleRun& run, const SampleSpec& spec) {
  const render::Scene& scene = run.built.scene;
  std::optional<AnalyticScorer> scorer;
  if (spec.datapoints && !scene.objects.empty()) {
    AnalyticScorerOptions metric = spec.metric;
    metric.gripper = spec.gripper;
    scorer.emplace(scene, metric);
    run.metric_names = {"ferrari_canny", "robust_ferrari_canny"};
  }
  const RandomStream metric_random(spec.seed);  // as `score --seed` draws them, grasp by grasp
  for (std::size_t i = 0; i < run.sample.grasps.size(); ++i) {
    const Grasp2D& g = run.sample.grasps[i];
    // Crops of the inpainted image where holes were filled, as gqcnn's are.
    const cv::Mat& image = run.sample.inpainted.empty() ? run.frame.depth : run.sample.inpainted;
    run.crops.push_back(crop_grasp(image, g, {}, run.frame.mask));
    if (!spec.datapoints) continue;
    const GraspCrop& crop = run.crops.back();
    GraspDatapoint d;
    d.depth_crop = crop.depth;
    if (!crop.mask.empty()) {
      cv::Mat binary = crop.mask > 0;  // autolab_core's binary masks: 255 on the object
      d.mask_crop = binary;
    }
    d.hand_pose = g.hand_pose(scene.intrinsics);
    d.collision_free = !run.in_collision[i];
    const std::uint16_t object = object_at(run.frame.mask, g.center);
    // The mask's id, 1 for the first object: 0 must stay free for grasps on no object, so the
    // labels start at 1, not at Dex-Net's 0 (docs/formats.md).
    d.object_label = object;
    d.pose_label = object > 0 && object <= run.built.objects.size()
                       ? static_cast<std::uint32_t>(run.built.objects[object - 1].stable_pose)
                       : 0;
    d.intrinsics = scene.intrinsics;
    d.camera_pose = scene.camera_pose;
    if (scorer) {
      RandomStream stream = metric_random.substream(i);
      const AnalyticScore score = scorer->score(g, stream);
      d.metrics = {{"ferrari_canny", score.epsilon},
                   {"robust_ferrari_canny", score.robust_epsilon}};
    }
    run.datapoints.push_back(std::move(d));
  }
}

// Everything after the frame: sampling, collisions, crops, datapoints.
void sample_frame(SampleRun& run, const SampleSpec& spec) {
  run.gripper = spec.gripper;
  RandomStream random(spec.seed);
  const bool on_mask = spec.use_mask && !run.frame.mask.empty();
  const cv::Mat mask = on_mask ? run.frame.mask : cv::Mat();
  if (spec.kind == SamplerKind::kUniform) {
    run.uniform = sample_uniform_grasps(run.frame.depth, spec.uniform, spec.num_grasps,
                                        spec.gripper.max_opening, random, mask);
    run.sample.grasps = run.uniform->grasps;
  } else {
    run.sample =
        sample_antipodal_grasps(run.frame.depth, run.built.scene.intrinsics, spec.num_grasps,
                                spec.sampler, spec.gripper.max_opening, random, mask);
  }
  const auto asked = static_cast<std::size_t>(spec.num_grasps);
  const std::string shortfall = run.uniform
                                    ? (spec.uniform.grid ? "" : run.uniform->shortfall(asked))
                                    : run.sample.diagnostics.shortfall(asked);
  if (!shortfall.empty()) run.warnings.push_back(shortfall);
  if (const std::size_t holes = run.sample.diagnostics.pixels_without_return; holes > 0)
    run.warnings.push_back(
        std::to_string(holes) + " of " + std::to_string(run.frame.depth.total()) +
        " pixels have no return" +
        (run.sample.inpainted.empty()
             ? std::string(": no contact or grasp depth comes from them")
             : std::string(": inpainted for edges, normals and crops; no contact or grasp depth "
                           "comes from them")));
  check_collisions(run, spec);
  crop_grasps(run, spec);
  if (spec.datapoints && run.metric_names.empty())
    run.warnings.push_back(
        "the dataset has no metric fields: a depth image alone has no meshes to score on");
}

}  // namespace

void SampleSpec::validate() const {
  if (num_grasps < 1) throw Error("grasps: expected at least 1, got " + std::to_string(num_grasps));
  sampler.validate("sampler");
  uniform.validate("uniform sampler");
  gripper.validate("gripper");
}

GraspFile SampleRun::grasp_file() const {
  GraspFile file;
  file.grasps = sample.grasps;
  for (std::size_t i = 0; i < sample.grasps.size(); ++i)
    file.ids.push_back(static_cast<std::int64_t>(i));
  file.intrinsics = built.scene.intrinsics;
  file.camera_pose = built.scene.camera_pose;
  file.gripper = gripper;
  file.collision_check = collision_check_name(collision_check);
  if (collision_check == CollisionCheck::kOccupancy)
    file.unknown_space = unknown_occupied ? "occupied" : "free";
  file.in_collision = in_collision;
  file.diagnostics = uniform ? uniform->to_json() : sample.diagnostics.to_json();
  file.warnings = warnings;
  return file;
}

SampleRun run_sample(const SceneSpec& scene, const SampleSpec& spec) {
  spec.validate();
  SampleRun run;
  run.built = build_scene(scene);
  run.frame = render::make_renderer(run.built.backend)->render(run.built.scene);
  for (const auto& o : run.built.objects)
    run.warnings.insert(run.warnings.end(), o.warnings.begin(), o.warnings.end());
  sample_frame(run, spec);
  return run;
}

SampleRun run_sample(const cv::Mat& depth, const render::CameraIntrinsics& intrinsics,
                     const render::RigidTransform& camera_pose, const SampleSpec& spec,
                     const cv::Mat& mask) {
  spec.validate();
  const int least = 2 * spec.sampler.downsample;
  if (depth.cols < least || depth.rows < least)
    throw Error("the depth image (" + std::to_string(depth.cols) + " x " +
                std::to_string(depth.rows) + " pixels) is too small for --downsample " +
                std::to_string(spec.sampler.downsample));
  SampleRun run;
  render::Scene& scene = run.built.scene;
  scene.intrinsics = intrinsics;
  scene.camera_pose = camera_pose;
  scene.table.enabled = false;
  double deepest = 0.0;
  cv::minMaxLoc(depth, nullptr, &deepest);
  render::check_octree_resolution(spec.octree_resolution,
                                  render::scene_reach(scene, false) + deepest);
  if (!mask.empty() && (mask.type() != CV_16UC1 || mask.size() != depth.size()))
    throw Error("the mask must be uint16 object ids of the depth image's size");
  run.frame.depth = depth;
  run.frame.mask = mask;
  sample_frame(run, spec);
  return run;
}

}  // namespace graspscope::sessions
