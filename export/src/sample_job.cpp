#include "graspscope/export/sample_job.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/overlays/crop_montage.hpp"
#include "graspscope/overlays/sampling_figure.hpp"
#include "graspscope/render/occupancy_map.hpp"
#include "graspscope/render/point_cloud.hpp"
#include "graspscope/sessions/analytic_scorer.hpp"
#include "graspscope/sessions/grasp_collision.hpp"
#include "graspscope/sessions/grasp_crop.hpp"
#include "graspscope/sessions/grasp_json.hpp"
#include "graspscope/sessions/tensor_dataset.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kMontageCrops = 64;

// The object id under a pixel of the mask (0 off every object).
std::uint16_t object_at(const cv::Mat& mask, const Eigen::Vector2d& pixel) {
  if (mask.empty()) return 0;
  const int r = std::clamp(static_cast<int>(std::lround(pixel.y())), 0, mask.rows - 1);
  const int c = std::clamp(static_cast<int>(std::lround(pixel.x())), 0, mask.cols - 1);
  return mask.at<std::uint16_t>(r, c);
}

// Everything after the frame: sampling, collision, grasps.json, figures, dataset.
SampleSummary sample_frame(const render::Frame& frame, const render::Scene& scene,
                           const std::vector<int>& stable_poses, const SampleJob& job,
                           const fs::path& out, Manifest& manifest) {
  const render::CameraIntrinsics& k = scene.intrinsics;
  RandomStream random(job.seed);
  const cv::Mat sample_mask = job.use_mask && !scene.objects.empty() ? frame.mask : cv::Mat();
  const sessions::AntipodalSample sample = sessions::sample_antipodal_grasps(
      frame.depth, k, job.num_grasps, job.sampler, random, sample_mask);

  // Collisions: exactly against the meshes when the scene has them, else against the depth's
  // occupancy.
  std::optional<render::OccupancyMap> occupancy;
  if (scene.objects.empty()) {
    const auto points =
        render::transform_points(render::deproject_depth(frame.depth, k), scene.camera_pose);
    occupancy.emplace(points, scene.camera_pose.translation.cast<float>(),
                      job.files.octree_resolution);
  }
  SampleSummary summary;
  summary.collision_check = sessions::collision_check_name(
      occupancy ? sessions::CollisionCheck::kOccupancy : sessions::CollisionCheck::kMesh);
  nlohmann::json grasps = sessions::grasps_to_json(sample.grasps, k);
  std::vector<bool> collides(sample.grasps.size());
  for (std::size_t i = 0; i < sample.grasps.size(); ++i) {
    const sessions::CollisionResult result =
        occupancy ? sessions::check_collision(sample.grasps[i], k, scene.camera_pose, job.gripper,
                                              *occupancy)
                  : sessions::check_collision(sample.grasps[i], scene, job.gripper);
    collides[i] = result.in_collision;
    grasps[i]["collision"] = result.in_collision;
    summary.in_collision += result.in_collision;
  }
  summary.grasps = sample.grasps.size();
  summary.diagnostics = sample.diagnostics.to_json();

  write_json_file(out / "grasps.json",
                  {{"schema", "graspscope.grasps/1"},
                   {"camera",
                    {{"intrinsics", render::intrinsics_json(k)},
                     {"pose_camera_to_world", matrix_json(scene.camera_pose.isometry().matrix())}}},
                   {"gripper",
                    {{"max_opening", job.gripper.max_opening},
                     {"jaw_width", job.gripper.jaw_width},
                     {"jaw_length", job.gripper.jaw_length},
                     {"jaw_depth", job.gripper.jaw_depth}}},
                   {"collision_check", summary.collision_check},
                   {"diagnostics", summary.diagnostics},
                   {"grasps", grasps}});
  manifest.add("grasps.json", "antipodal grasps with the sampler's diagnostics and collisions");
  overlays::write_sampling_figure(frame.depth, sample, collides, k, job.gripper, {},
                                  out / "sampling.png");
  manifest.add("sampling.png", "sampling stages: edges, edge normals, grasps (Figure 5.1)");

  std::vector<cv::Mat> crops;
  std::vector<std::string> captions;
  // With meshes known, dataset points carry Dex-Net's metrics from the analytic scorer.
  std::optional<sessions::TensorDatasetWriter> dataset;
  std::optional<sessions::AnalyticScorer> scorer;
  if (job.dataset && !scene.objects.empty()) {
    sessions::AnalyticScorerOptions metric = job.metric;
    metric.gripper = job.gripper;
    scorer.emplace(scene, metric);
  }
  if (job.dataset)
    dataset.emplace(*job.dataset,
                    scorer ? std::vector<std::string>{"ferrari_canny", "robust_ferrari_canny"}
                           : std::vector<std::string>{});
  const RandomStream metric_random(job.seed);  // as `score --seed` draws them, grasp by grasp
  for (std::size_t i = 0; i < sample.grasps.size(); ++i) {
    const sessions::Grasp2D& g = sample.grasps[i];
    const sessions::GraspCrop crop = sessions::crop_grasp(frame.depth, g, {}, frame.mask);
    if (crops.size() < kMontageCrops) {
      crops.push_back(crop.depth);
      captions.push_back("grasp " + std::to_string(i));
    }
    if (!dataset) continue;
    sessions::GraspDatapoint d;
    d.depth_crop = crop.depth;
    if (!crop.mask.empty()) {
      cv::Mat binary = crop.mask > 0;  // autolab_core's binary masks: 255 on the object
      d.mask_crop = binary;
    }
    d.hand_pose = g.hand_pose(k);
    d.collision_free = !collides[i];
    const std::uint16_t object = object_at(frame.mask, g.center);
    d.object_label = object;
    d.pose_label = object > 0 && object <= stable_poses.size()
                       ? static_cast<std::uint32_t>(stable_poses[object - 1])
                       : 0;
    d.intrinsics = k;
    d.camera_pose = scene.camera_pose;
    if (scorer) {
      RandomStream stream = metric_random.substream(i);
      const sessions::AnalyticScore score = scorer->score(g, stream);
      d.metrics = {{"ferrari_canny", score.epsilon},
                   {"robust_ferrari_canny", score.robust_epsilon}};
    }
    dataset->add(d);
  }
  overlays::write_crop_montage(crops, captions,
                               crops.empty()
                                   ? "no grasps, no crops"
                                   : "aligned crops: 32 x 32, jaw axis along x, gray_r per crop",
                               {}, out / "crops.png");
  manifest.add("crops.png", "aligned 32 x 32 crops of the first grasps (Figure 5.2)");
  if (dataset) {
    const std::size_t points = dataset->finish();
    Manifest dataset_manifest("sample", manifest.to_json()["made_by"]["options"], job.seed);
    dataset_manifest.add("config.json",
                         "Dex-Net tensor dataset: " + std::to_string(points) + " datapoints");
    dataset_manifest.add("tensors/", "fields as <field>_%05d.npz (key arr_0)");
    dataset_manifest.write(*job.dataset);
    if (!scorer)
      summary.warnings.push_back(
          "the dataset has no metric fields: a depth image alone has no meshes to score on");
  }
  manifest.write(out);
  return summary;
}

}  // namespace

nlohmann::json SampleSummary::to_json() const {
  return {{"grasps", grasps},
          {"in_collision", in_collision},
          {"collision_check", collision_check},
          {"diagnostics", diagnostics},
          {"warnings", warnings}};
}

namespace {

// A dataset folder must be new or empty, so that no stale shard outlives a run.
void check_dataset_folder(const std::optional<fs::path>& dataset) {
  if (!dataset) return;
  std::error_code ec;
  if (fs::exists(*dataset, ec) && !fs::is_directory(*dataset, ec))
    throw_file_error(*dataset, "--dataset must be a folder, this is a file");
  if (fs::is_directory(*dataset, ec) && !fs::is_empty(*dataset, ec))
    throw_file_error(*dataset,
                     "--dataset folder is not empty (a dataset would mix with what is there)");
}

}  // namespace

SampleSummary run_sample_job(const sessions::SceneSpec& spec, const SampleJob& job,
                             const fs::path& out, Manifest& manifest) {
  check_dataset_folder(job.dataset);
  const sessions::BuiltScene built = sessions::build_scene(spec);
  job.sampler.validate("sampler");
  job.gripper.validate("gripper");
  job.files.validate(scene_reach(built.scene, true));
  auto renderer = render::make_renderer();
  const render::Frame frame = renderer->render(built.scene);
  write_frame_files(frame, built.scene, out, "", job.files, manifest);
  sessions::write_scene_file(spec, out / "scene.yaml");
  manifest.add("scene.yaml", "the scene sampled, for `score --scene`");
  std::vector<int> stable_poses;
  for (const auto& o : built.objects) stable_poses.push_back(o.stable_pose);
  SampleSummary summary = sample_frame(frame, built.scene, stable_poses, job, out, manifest);
  for (const auto& o : built.objects)
    summary.warnings.insert(summary.warnings.end(), o.warnings.begin(), o.warnings.end());
  return summary;
}

SampleSummary run_sample_job(const cv::Mat& depth, const render::CameraIntrinsics& intrinsics,
                             const render::RigidTransform& camera_pose, const SampleJob& job,
                             const fs::path& out, Manifest& manifest) {
  check_dataset_folder(job.dataset);
  job.sampler.validate("sampler");
  job.gripper.validate("gripper");
  render::Scene scene;
  scene.intrinsics = intrinsics;
  scene.camera_pose = camera_pose;
  scene.table.enabled = false;
  const int least = 2 * job.sampler.downsample;
  if (depth.cols < least || depth.rows < least)
    throw Error("the depth image (" + std::to_string(depth.cols) + " x " +
                std::to_string(depth.rows) + " pixels) is too small for --downsample " +
                std::to_string(job.sampler.downsample));
  double deepest = 0.0;
  cv::minMaxLoc(depth, nullptr, &deepest);
  // The collision check builds an OctoMap of the depth whatever --formats says.
  FrameFileOptions octree = job.files;
  octree.formats.occupancy = true;
  octree.validate(scene_reach(scene, false) + deepest);  // every return lies this close
  render::Frame frame;
  frame.depth = depth;
  FrameFileOptions files = job.files;
  files.formats.color = files.formats.mask = false;  // a depth image has neither
  write_frame_files(frame, scene, out, "", files, manifest);
  return sample_frame(frame, scene, {}, job, out, manifest);
}

}  // namespace graspscope::exporting
