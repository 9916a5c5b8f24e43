#include "graspscope/export/sample_job.hpp"

#include <algorithm>

#include "graspscope/core/error.hpp"
#include "graspscope/overlays/crop_montage.hpp"
#include "graspscope/overlays/sampling_figure.hpp"
#include "sampler_edges_file.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kMontageCrops = 64;

void write_dataset(const sessions::SampleRun& run, const fs::path& folder, const Manifest& manifest,
                   std::uint64_t seed) {
  sessions::TensorDatasetWriter dataset(folder, run.metric_names);
  for (const sessions::GraspDatapoint& d : run.datapoints) dataset.add(d);
  const std::size_t points = dataset.finish();
  Manifest dataset_manifest("sample", manifest.to_json()["made_by"]["options"], seed);
  dataset_manifest.add("config.json",
                       "Dex-Net tensor dataset: " + std::to_string(points) + " datapoints");
  dataset_manifest.add("tensors/", "fields as <field>_%05d.npz (key arr_0)");
  dataset_manifest.write(folder);
}

// Everything after the frame files: grasps.json, figures, dataset.
SampleSummary write_sample(const sessions::SampleRun& run, const SampleJob& job,
                           const fs::path& out, Manifest& manifest) {
  const sessions::GraspFile file = run.grasp_file();
  if (!run.uniform) {  // the edge points, for `figure sampling --in grasps.json`
    write_sampler_edges_file(run.sample.edges, out / kSamplerEdgesFile);
    manifest.add(kSamplerEdgesFile, "the sampler's edge points: N x 4 float64 x, y, nx, ny");
  }
  sessions::write_grasps_file(file, out / "grasps.json");
  manifest.add("grasps.json", "antipodal grasps with the sampler's diagnostics and collisions");
  if (!run.uniform) {  // the uniform sampler has no stages to draw
    overlays::write_sampling_figure(run.frame.depth, run.sample, run.in_collision,
                                    run.built.scene.intrinsics, run.gripper, {},
                                    out / "sampling.png");
    manifest.add("sampling.png", "sampling stages: edges, edge normals, grasps (Figure 5.1)");
  }
  std::vector<cv::Mat> crops;
  std::vector<std::string> captions;
  overlays::CropMontageOptions montage;
  for (std::size_t i = 0; i < run.crops.size() && i < kMontageCrops; ++i) {
    crops.push_back(run.crops[i].depth);
    captions.push_back("grasp " + std::to_string(i));  // its id in grasps.json
    const auto tips = run.sample.grasps[i].endpoints(run.built.scene.intrinsics);
    montage.jaws.push_back(
        {run.crops[i].transform.to_crop(tips[0]), run.crops[i].transform.to_crop(tips[1])});
  }
  overlays::write_crop_montage(crops, captions,
                               crops.empty() ? "no grasps, no crops"
                                             : "aligned crops: 32 x 32, jaw axis along x, jaws "
                                               "in orange",
                               montage, out / "crops.png");
  manifest.add("crops.png", "aligned 32 x 32 crops of the first grasps (Figure 5.2)");
  if (job.dataset) write_dataset(run, *job.dataset, manifest, job.spec.seed);
  manifest.write(out);

  SampleSummary summary;
  summary.grasps = file.grasps.size();
  summary.in_collision =
      static_cast<std::size_t>(std::count(run.in_collision.begin(), run.in_collision.end(), true));
  summary.collision_check = file.collision_check;
  summary.unknown_space = file.unknown_space;
  summary.diagnostics = file.diagnostics;
  summary.warnings = run.warnings;
  return summary;
}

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

// The job's spec as it runs: datapoints when a dataset is asked for, the frame files' octree.
sessions::SampleSpec spec_of(const SampleJob& job) {
  sessions::SampleSpec spec = job.spec;
  spec.datapoints = job.dataset.has_value();
  spec.octree_resolution = job.files.octree_resolution;
  return spec;
}

}  // namespace

nlohmann::json SampleSummary::to_json() const {
  return {
      {"grasps", grasps},
      {"in_collision", in_collision},
      {"collision_check", collision_check},
      {"unknown_space", unknown_space.empty() ? nlohmann::json() : nlohmann::json(unknown_space)},
      {"diagnostics", diagnostics},
      {"warnings", warnings}};
}

SampleSummary run_sample_job(const sessions::SceneSpec& scene, const SampleJob& job,
                             const fs::path& out, Manifest& manifest) {
  check_dataset_folder(job.dataset);
  const sessions::SampleRun run = sessions::run_sample(scene, spec_of(job));
  job.files.validate(render::scene_reach(run.built.scene, true));
  manifest.begin(out);
  write_frame_files(run.frame, run.built.scene, out, "", job.files, manifest);
  sessions::write_scene_file(scene, out / "scene.yaml");
  manifest.add("scene.yaml", "the scene sampled, for `score --scene`");
  return write_sample(run, job, out, manifest);
}

SampleSummary run_sample_job(const cv::Mat& depth, const render::CameraIntrinsics& intrinsics,
                             const render::RigidTransform& camera_pose, const SampleJob& job,
                             const fs::path& out, Manifest& manifest, const cv::Mat& mask) {
  check_dataset_folder(job.dataset);
  const sessions::SampleRun run =
      sessions::run_sample(depth, intrinsics, camera_pose, spec_of(job), mask);
  FrameFileOptions files = job.files;
  files.formats.color = files.formats.mask = false;  // a depth image has neither
  manifest.begin(out);
  write_frame_files(run.frame, run.built.scene, out, "", files, manifest);
  return write_sample(run, job, out, manifest);
}

}  // namespace graspscope::exporting
