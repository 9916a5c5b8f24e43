// graspscope score GRASPS.json (--scene S | --model M.onnx | --predictions P) --out DIR: a
// quality distribution, expected quality and class for every grasp, into qualities.json.
#include <iostream>
#include <opencv2/core.hpp>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/manifest.hpp"
#include "graspscope/core/progress.hpp"
#include "graspscope/export/binning_json.hpp"
#include "graspscope/export/qualities_file.hpp"
#include "graspscope/overlays/quality_figure.hpp"
#include "graspscope/render/depth_image_file.hpp"
#include "graspscope/sessions/analytic_scorer.hpp"
#include "graspscope/sessions/grasp_crop.hpp"
#include "graspscope/sessions/grasp_json.hpp"
#include "graspscope/sessions/network_scorer.hpp"
#include "graspscope/sessions/predictions_file.hpp"
#include "graspscope/sessions/scene_spec.hpp"
#include "quality_options.hpp"
#include "scene_options.hpp"

namespace graspscope::app {
namespace fs = std::filesystem;
namespace {

struct ScoreOptions {
  std::string grasps, out;
  std::string scene, model, predictions, depth;
  sessions::AnalyticScorerOptions analytic;
  std::vector<double> bins;
  std::string bins_file;
  sessions::NetworkOptions network;
  std::string layout = "nchw";
  std::string outputs = "logits";
  std::uint64_t seed = 0;
  bool json = false;
};

bool is_scene_file(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  return ext == ".yaml" || ext == ".yml";
}

// The scene the grasps were sampled on, seen by the grasp file's camera.
sessions::BuiltScene scene_for(const ScoreOptions& o, const sessions::GraspFile& grasps) {
  sessions::SceneSpec spec;
  if (is_scene_file(o.scene)) {
    spec = sessions::read_scene_file(o.scene);
  } else {
    sessions::ObjectSpec object;  // a mesh placed as `sample MESH` places it by default
    object.mesh = o.scene;
    spec.objects = {object};
  }
  spec.camera.intrinsics = grasps.intrinsics;
  spec.camera.pose = grasps.camera_pose;
  return sessions::build_scene(spec);
}

int run(ScoreOptions& o, const CLI::App& command) {
  const int chosen = !o.scene.empty() + !o.model.empty() + !o.predictions.empty();
  if (chosen != 1) throw Error("give exactly one of --scene, --model, --predictions");
  const sessions::GraspFile grasps = sessions::read_grasps_file(o.grasps);
  Manifest manifest("score", recorded_options(command), o.seed);
  std::vector<exporting::ScoredGrasp> scored(grasps.grasps.size());
  for (std::size_t i = 0; i < scored.size(); ++i) scored[i].id = grasps.ids[i];
  // The depth image: the network's input; for the other scorers the figure's background, when
  // there is one.
  const fs::path depth_path =
      o.depth.empty() ? fs::path(o.grasps).parent_path() / "depth.npy" : fs::path(o.depth);
  cv::Mat depth;
  if (!o.model.empty() || !o.depth.empty() || fs::exists(depth_path))
    depth = render::read_depth_image(depth_path, grasps.intrinsics, "the grasp file's camera");
  nlohmann::json scorer;
  std::vector<std::string> object_names;

  if (!o.scene.empty()) {
    if (!o.bins.empty()) o.analytic.bins.edges = o.bins;
    if (!o.bins_file.empty()) o.analytic.bins = exporting::read_metric_bins(o.bins_file);
    o.analytic.gripper = grasps.gripper;
    const sessions::BuiltScene built = scene_for(o, grasps);
    const sessions::AnalyticScorer analytic(built.scene, o.analytic);
    for (const auto& obj : built.objects) object_names.push_back(obj.name);
    Progress progress("score", scored.size(), Progress::stderr_is_terminal());
    const RandomStream random(o.seed);
    for (std::size_t i = 0; i < scored.size(); ++i) {
      RandomStream stream = random.substream(static_cast<std::uint64_t>(grasps.ids[i]));
      scored[i].analytic = analytic.score(grasps.grasps[i], stream);
      scored[i].quality = scored[i].analytic->quality;
      progress.advance();
    }
    const auto& m = o.analytic.metric;
    const auto& u = o.analytic.uncertainty;
    scorer = {{"kind", "analytic"},
              {"metric", "robust_ferrari_canny"},
              {"scene", o.scene},
              {"friction", m.friction},
              {"cone_facets", m.cone_facets},
              {"soft_fingers", m.soft_fingers},
              {"finger_radius", m.finger_radius},
              {"torque_scale", m.torque_scale > 0 ? nlohmann::json(m.torque_scale)
                                                  : nlohmann::json("object default")},
              {"samples", u.samples},
              {"grasp_sigma_t", u.grasp_translation_sigma},
              {"grasp_sigma_r", u.grasp_rotation_sigma},
              {"object_sigma_t", u.object_translation_sigma},
              {"object_sigma_r", u.object_rotation_sigma},
              {"friction_sigma", u.friction_sigma},
              {"bin_edges", o.analytic.bins.edges},
              {"seed", o.seed}};
  } else if (!o.model.empty()) {
    o.network.layout =
        o.layout == "nhwc" ? sessions::ImageLayout::kNhwc : sessions::ImageLayout::kNchw;
    o.network.output = sessions::parse_model_outputs(o.outputs, "--outputs");
    const sessions::NetworkScorer network(o.model, o.network);
    std::vector<cv::Mat> crops;
    std::vector<double> depths;
    for (const auto& g : grasps.grasps) {
      crops.push_back(sessions::crop_grasp(depth, g).depth);
      depths.push_back(g.depth);
    }
    const std::vector<sessions::Quality> q = network.score(crops, depths);
    for (std::size_t i = 0; i < scored.size(); ++i) scored[i].quality = q[i];
    scorer = {{"kind", "network"},
              {"model", o.model},
              {"depth", depth_path.string()},
              {"classes", network.classes()},
              {"image_input", o.network.image_input},
              {"pose_input", o.network.pose_input},
              {"layout", o.layout},
              {"image_mean", o.network.image_mean},
              {"image_std", o.network.image_std},
              {"pose_mean", o.network.pose_mean},
              {"pose_std", o.network.pose_std},
              {"outputs", o.outputs}};
  } else {
    const auto outputs = sessions::parse_model_outputs(o.outputs, "--outputs");
    const std::vector<sessions::Quality> q =
        sessions::read_predictions(o.predictions, grasps.ids, outputs);
    for (std::size_t i = 0; i < scored.size(); ++i) scored[i].quality = q[i];
    scorer = {{"kind", "predictions"}, {"file", o.predictions}, {"outputs", o.outputs}};
  }

  const exporting::QualitySummary summary =
      exporting::write_qualities_file(scored, scorer, object_names, o.out, manifest);
  if (!depth.empty()) {
    std::vector<double> expected;
    for (const auto& s : scored) expected.push_back(s.quality.expected);
    overlays::write_quality_figure(depth, grasps.grasps, expected, grasps.intrinsics,
                                   grasps.gripper, {}, fs::path(o.out) / "qualities.png");
    manifest.add("qualities.png", "grasps on the depth image coloured by expected quality");
  }
  manifest.write(o.out);
  if (o.json) {
    nlohmann::json report = summary.to_json();
    report["out"] = o.out;
    std::cout << report.dump(2) << "\n";
    return 0;
  }
  std::cerr << "graspscope: scored " << summary.grasps << " grasps from " << o.grasps << " ("
            << scorer["kind"].get<std::string>() << "), mean expected quality "
            << summary.mean_expected_quality << ", into " << o.out << "\n";
  return 0;
}

}  // namespace

void add_score_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<ScoreOptions>();
  CLI::App* cmd = app.add_subcommand(
      "score",
      "Score the grasps of GRASPS.json (as `sample` writes it) and write qualities.json into "
      "--out: each grasp's distribution p over the quality classes, its expected quality "
      "E = sum p_k z_k and its most likely class; and qualities.png, the grasps on the depth "
      "image coloured by E, when the depth image is there. One scorer: --scene (analytic robust "
      "Ferrari-Canny on the scene's meshes, no network needed), --model (an ONNX network on the "
      "aligned depth crops) or --predictions (any model's outputs, matched by grasp id).");
  cmd->add_option("grasps", options->grasps, "grasps.json from `sample`")->required();
  cmd->add_option("--out", options->out, "Output folder (created if missing)")->required();
  auto* scene = cmd->add_option("--scene", options->scene,
                                "Analytic: the scene the grasps were sampled on, a scene .yaml "
                                "or a mesh placed as `sample MESH` places it");
  auto* model = cmd->add_option("--model", options->model, "Network: an ONNX model file");
  auto* predictions = cmd->add_option(
      "--predictions", options->predictions,
      "Predictions: .npy N x K (row = grasp id) or .csv with an id column, per-grasp logits or "
      "probabilities; an N-vector or one value column is p(positive)");
  scene->excludes(model)->excludes(predictions);
  model->excludes(predictions);

  auto& a = options->analytic;
  add_metric_options(*cmd, a.metric);
  add_uncertainty_options(*cmd, a.uncertainty, "--samples",
                          "Analytic: perturbations per grasp (default 25)");
  cmd->add_option("--bins", options->bins,
                  "Analytic: ascending epsilon edges of classes 1..K-1 (K - 2 values; default "
                  "0.0005,0.001,0.0015,0.002 for six classes: the top one is Dex-Net's positive)")
      ->delimiter(',');
  cmd->add_option("--bins-file", options->bins_file,
                  "Analytic: the edges of a saved binning: `bins --json` output or an audit.json")
      ->excludes("--bins");
  cmd->add_option("--seed", options->seed, "Analytic: seed of the perturbations")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);

  auto& n = options->network;
  cmd->add_option("--depth", options->depth,
                  "Network: the depth image the grasps were sampled on (default: depth.npy "
                  "beside GRASPS.json)");
  cmd->add_option("--image-input", n.image_input, "Network: the depth-crop input's name")
      ->capture_default_str();
  cmd->add_option("--pose-input", n.pose_input,
                  "Network: the grasp-depth input's name ('' for an image-only model)")
      ->capture_default_str();
  cmd->add_option("--layout", options->layout, "Network: crop layout, nchw or nhwc")
      ->capture_default_str()
      ->check(CLI::IsMember({"nchw", "nhwc"}));
  cmd->add_option("--image-mean", n.image_mean, "Network: crops enter as (x - mean) / std")
      ->capture_default_str();
  cmd->add_option("--image-std", n.image_std, "Network: the crops' normalising deviation")
      ->capture_default_str();
  cmd->add_option("--pose-mean", n.pose_mean, "Network: depths enter as (x - mean) / std")
      ->capture_default_str();
  cmd->add_option("--pose-std", n.pose_std, "Network: the depths' normalising deviation")
      ->capture_default_str();
  cmd->add_option("--batch", n.batch_size, "Network: grasps per forward pass")
      ->capture_default_str()
      ->check(CLI::Range(1, 65536));
  cmd->add_option("--outputs", options->outputs,
                  "Network and predictions: the values are logits (soft-max applied) or "
                  "probabilities")
      ->capture_default_str()
      ->check(CLI::IsMember({"logits", "probabilities"}));
  cmd->add_flag("--json", options->json, "Print a machine-readable summary on stdout");
  cmd->callback(
      [options, cmd, &action] { action = [options, cmd] { return run(*options, *cmd); }; });
}

}  // namespace graspscope::app
