// graspscope sample INPUT --out DIR: antipodal grasps on a rendered mesh or on a depth image, with
// the sampler's diagnostics, collision checks, figures and optionally a Dex-Net tensor dataset.
#include <iostream>
#include <opencv2/core/mat.hpp>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/export/sample_job.hpp"
#include "graspscope/render/depth_image_file.hpp"
#include "scene_options.hpp"
#include "schema_options.hpp"
#include "shared_options.hpp"

namespace graspscope::app {
namespace {

struct SampleOptions {
  std::string input;
  std::string out;
  std::string dataset;
  SceneOptions scene;
  std::string sampler = "antipodal";
  double depth_scale = render::kUint16DepthScale;
  std::string unknown_space = "occupied";
  std::string mask;
  exporting::SampleJob job;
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
  o.scene.apply_camera(spec.camera);
  if (const auto pose = o.scene.camera_pose(spec.camera.intrinsics)) spec.camera.pose = pose;
  return spec;
}

// The keys of the session file's gripper and sampler sections that `sample` takes as options.
void visit_sample(sessions::OptionVisitor& v, sessions::SampleSpec& spec) {
  sessions::visit_gripper(v, spec.gripper);
  sessions::visit_antipodal_sampler(v, spec.sampler);
}

int run(SampleOptions& o, const CLI::App& command) {
  if (!o.dataset.empty()) o.job.dataset = o.dataset;
  o.job.files = o.scene.frame_files();
  o.job.files.formats.scene = false;
  Manifest manifest("sample", recorded_options(command), o.job.spec.seed);
  exporting::SampleSummary summary;
  // Everything that can be wrong with the input fails before the first file is written.
  if (is_depth_image(o.input)) {
    const sessions::CameraSpec view = o.scene.camera_spec();
    const render::CameraIntrinsics& k = view.intrinsics;
    const cv::Mat depth = render::read_depth_image(
        o.input, k, "give --intrinsics or --width/--height", o.depth_scale);
    const auto pose = o.scene.camera_pose(k);
    render::RigidTransform camera = pose ? *pose : render::top_down_camera(view.height);
    camera.from_frame = k.frame;
    const cv::Mat mask = o.mask.empty() ? cv::Mat() : render::read_mask_image(o.mask, k);
    summary = exporting::run_sample_job(depth, k, camera, o.job, o.out, manifest, mask);
  } else {
    if (!o.mask.empty())
      throw Error("--mask is for a depth image input; " + o.input +
                  " is rendered with its own object mask");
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
            << " in collision, " << summary.collision_check << " check"
            << (summary.unknown_space.empty() ? "" : ", unseen space " + summary.unknown_space)
            << ") from " << o.input << " into " << o.out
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
  add_out_option(*cmd, options->out);
  add_scene_options(*cmd, options->scene);
  auto& spec = options->job.spec;
  cmd->add_option("--grasps", spec.num_grasps, "Number of grasps to sample")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  auto schema = std::make_shared<SchemaOptions>(
      *cmd, std::map<std::string, std::string>{
                {"max_opening", "--gripper-width"},
                {"depth_gradient_threshold", "--gradient-threshold"},
                {"gaussian_sigma", "--sigma"},
                {"max_rejection_samples", "--rejection-samples"},
                {"min_distance_from_border", "--border"},
            });
  schema->declare([&](sessions::OptionVisitor& v) { visit_sample(v, spec); });
  cmd->add_option("--sampler", options->sampler,
                  "antipodal: gqcnn's sampler, the options above; uniform: grasps spread over the "
                  "image, on and off the objects, on a grid or at --grasps random centres "
                  "(the --uniform-* options)")
      ->capture_default_str()
      ->check(CLI::IsMember({"antipodal", "uniform"}));
  auto uniform = std::make_shared<SchemaOptions>(
      *cmd,
      std::map<std::string, std::string>{{"grid", "--uniform-grid"},
                                         {"step", "--uniform-step"},
                                         {"angles", "--uniform-angles"},
                                         {"min_distance_from_border", "--uniform-border"},
                                         {"depth_offset", "--uniform-depth-offset"},
                                         {"depth_window", "--uniform-depth-window"}},
      "Uniform: ");
  uniform->declare(
      [&](sessions::OptionVisitor& v) { sessions::visit_uniform_sampler(v, spec.uniform); });
  cmd->add_flag("!--anywhere", spec.use_mask,
                "Sample edges anywhere, not only on the objects' mask (mesh input)");
  cmd->add_option("--mask", options->mask,
                  "Depth image input: a segmentation mask (gqcnn's segmask), .png or .npy, "
                  "non-zero = object; grasps are sampled on it only (not with --anywhere)");
  cmd->add_option("--unknown-space", options->unknown_space,
                  "Depth image input: space the camera did not see (behind surfaces, under pixels "
                  "without a return) collides (occupied) or not (free)")
      ->capture_default_str()
      ->check(CLI::IsMember({"occupied", "free"}));
  cmd->add_option("--depth-scale", options->depth_scale,
                  "Depth image input: metres per unit of a uint16 image (0.001: millimetres)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--dataset", options->dataset,
                  "Also write the grasps as a Dex-Net 2.0 tensor dataset into this folder");
  add_seed_option(*cmd, spec.seed, "Seed of the sampler");
  add_json_flag(*cmd, options->json);
  cmd->callback([options, schema, uniform, cmd, &action] {
    sessions::SampleSpec& spec = options->job.spec;
    schema->apply([&](sessions::OptionVisitor& v) { visit_sample(v, spec); });
    uniform->apply(
        [&](sessions::OptionVisitor& v) { sessions::visit_uniform_sampler(v, spec.uniform); });
    spec.kind = sessions::parse_sampler_kind(options->sampler, "--sampler");
    spec.unknown_occupied = options->unknown_space == "occupied";
    action = [options, cmd] { return run(*options, *cmd); };
  });
}

}  // namespace graspscope::app
