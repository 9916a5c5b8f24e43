// graspscope sample INPUT --out DIR: antipodal grasps on a rendered mesh or on a depth image, with
// the sampler's diagnostics, collision checks, figures and optionally a Dex-Net tensor dataset.
#include <iostream>
#include <opencv2/core/mat.hpp>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/export/sample_job.hpp"
#include "graspscope/render/depth_image_file.hpp"
#include "scene_options.hpp"

namespace graspscope::app {
namespace {

struct SampleOptions {
  std::string input;
  std::string out;
  std::string dataset;
  SceneOptions scene;
  exporting::SampleJob job;
  std::string normals = "gradient";
  bool json = false;
};

bool is_depth_image(const std::string& path) {
  return path.size() > 4 && path.compare(path.size() - 4, 4, ".npy") == 0;
}

// A scene file as it is (its camera set by any camera flags given), or one mesh placed by the
// scene flags.
sessions::SceneSpec scene_spec(const SampleOptions& o, const CLI::App& command) {
  const std::string ext = std::filesystem::path(o.input).extension().string();
  if (ext != ".yaml" && ext != ".yml") return o.scene.scene_spec(o.input);
  for (const char* flag : {"--scale", "--fit-size", "--stable-pose", "--no-table"})
    if (command.count(flag) > 0)
      throw Error(std::string(flag) + " places a mesh; " + o.input +
                  " is a scene file, which places its objects itself");
  sessions::SceneSpec spec = sessions::read_scene_file(o.input);
  spec.camera.intrinsics = o.scene.intrinsics();
  spec.camera.pose = o.scene.camera_pose(spec.camera.intrinsics);
  if (command.count("--camera-height") > 0) spec.camera.height = o.scene.camera_height;
  return spec;
}

int run(SampleOptions& o, const CLI::App& command) {
  if (!o.dataset.empty()) o.job.dataset = o.dataset;
  o.job.files = o.scene.frame_files();
  o.job.files.formats.scene = false;
  Manifest manifest("sample", recorded_options(command), o.job.seed);
  exporting::SampleSummary summary;
  // Everything that can be wrong with the input fails before the first file is written.
  if (is_depth_image(o.input)) {
    const render::CameraIntrinsics k = o.scene.intrinsics();
    const cv::Mat depth =
        render::read_depth_image(o.input, k, "give --intrinsics or --width/--height");
    const auto pose = o.scene.camera_pose(k);
    render::RigidTransform camera = pose ? *pose : render::top_down_camera(o.scene.camera_height);
    camera.from_frame = k.frame;
    summary = exporting::run_sample_job(depth, k, camera, o.job, o.out, manifest);
  } else {
    summary = exporting::run_sample_job(scene_spec(o, command), o.job, o.out, manifest);
  }
  if (o.json) {
    nlohmann::json report = summary.to_json();
    report["out"] = o.out;
    std::cout << report.dump(2) << "\n";
    return 0;
  }
  for (const auto& w : summary.warnings) std::cerr << "graspscope: warning: " << w << "\n";
  std::cerr << "graspscope: " << summary.grasps << " grasps (" << summary.in_collision
            << " in collision, " << summary.collision_check << " check) from " << o.input
            << " into " << o.out
            << "\n  sampler: " << summary.diagnostics["summary"].get<std::string>() << "\n";
  return 0;
}

}  // namespace

void add_sample_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<SampleOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sample",
      "Sample antipodal grasps (gqcnn's depth-image sampler, Dex-Net 2.0 settings) on INPUT: a "
      "mesh, rendered as `render` does, a scene .yaml (as `demo` uses), or a depth.npy (float32 "
      "metres) seen by --intrinsics. "
      "Writes "
      "grasps.json (grasps, per-stage diagnostics, collisions), scene.yaml (mesh or scene input), "
      "the frame files, sampling.png "
      "(edges, normals, grasps), crops.png (aligned crops) and manifest.json into --out.");
  cmd->add_option("input", options->input, "A mesh file, a scene .yaml, or a depth image as .npy")
      ->required();
  cmd->add_option("--out", options->out, "Output folder (created if missing)")->required();
  add_scene_options(*cmd, options->scene);
  auto& job = options->job;
  cmd->add_option("--grasps", job.num_grasps, "Number of grasps to sample")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--friction", job.sampler.friction,
                  "Friction coefficient of the antipodal cone test")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--gradient-threshold", job.sampler.depth_gradient_threshold,
                  "Depth gradient that makes an edge, metres per downsampled pixel")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--sigma", job.sampler.gaussian_sigma,
                  "Gaussian smoothing before the gradient, pixels")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--downsample", job.sampler.downsample,
                  "Edge detection on an image this many times smaller")
      ->capture_default_str()
      ->check(CLI::Range(1, 16));
  cmd->add_option("--rejection-samples", job.sampler.max_rejection_samples,
                  "Antipodal pairs drawn before giving up")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000000));
  cmd->add_option("--border", job.sampler.min_distance_from_border,
                  "Least distance of a grasp centre from the image border, pixels")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--min-depth-offset", job.sampler.min_depth_offset,
                  "Grasp depth below the nearest surface at the centre, lower bound, metres")
      ->capture_default_str();
  cmd->add_option("--max-depth-offset", job.sampler.max_depth_offset, "... upper bound, metres")
      ->capture_default_str();
  cmd->add_option("--gripper-width", job.sampler.gripper_width, "Gripper opening, metres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option(
         "--normals", options->normals,
         "Contact normals: gradient (gqcnn, first-order depth gradient), smoothed "
         "(dominant gradient direction over a Gaussian neighbourhood) or curvature "
         "(principal curvature direction of the Gaussian-smoothed depth, the thesis's 6.1)")
      ->capture_default_str()
      ->check(CLI::IsMember({"gradient", "smoothed", "curvature"}));
  cmd->add_option("--normal-sigma", job.sampler.normal_sigma,
                  "Neighbourhood of the smoothed normals, pixels")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("!--anywhere", job.use_mask,
                "Sample edges anywhere, not only on the objects' mask (mesh input)");
  cmd->add_option("--dataset", options->dataset,
                  "Also write the grasps as a Dex-Net 2.0 tensor dataset into this folder");
  cmd->add_option("--seed", job.seed, "Seed of the sampler")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", options->json, "Print a machine-readable summary on stdout");
  cmd->callback([options, cmd, &action] {
    options->job.gripper.max_opening = options->job.sampler.gripper_width;
    const std::string& normals = options->normals;
    options->job.sampler.normals =
        normals == "smoothed"    ? sessions::NormalEstimate::kSmoothedGradient
        : normals == "curvature" ? sessions::NormalEstimate::kCurvature
                                 : sessions::NormalEstimate::kImageGradient;
    action = [options, cmd] { return run(*options, *cmd); };
  });
}

}  // namespace graspscope::app
