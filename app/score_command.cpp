// graspscope score GRASPS.json (--scene S | --model M.onnx | --predictions P) --out DIR: a
// quality distribution, expected quality and class for every grasp, into qualities.json.
#include <iostream>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/manifest.hpp"
#include "graspscope/export/binning_json.hpp"
#include "graspscope/export/score_job.hpp"
#include "scene_options.hpp"
#include "schema_options.hpp"
#include "shared_options.hpp"

namespace graspscope::app {
namespace fs = std::filesystem;
namespace {

struct ScoreOptions {
  std::string grasps, out;
  std::string scene, model, predictions, depth;
  std::string bins_file;
  sessions::ScoreSpec spec;
  bool json = false;
};

// The keys of the session file's scorer sections that `score` takes as options.
void visit_analytic(sessions::OptionVisitor& v, sessions::ScorerSpec& s) {
  sessions::visit_ferrari_canny(v, s.analytic.metric);
  sessions::visit_pose_uncertainty(v, s.analytic.uncertainty);
  sessions::visit_metric_bins(v, s.analytic.bins);
}

int run(ScoreOptions& o, const CLI::App& command) {
  const int chosen = !o.scene.empty() + !o.model.empty() + !o.predictions.empty();
  if (chosen != 1) throw Error("give exactly one of --scene, --model, --predictions");
  sessions::ScoreSpec& spec = o.spec;
  sessions::ScorerSpec& scorer = spec.scorer;
  scorer.kind = !o.scene.empty()   ? sessions::ScorerKind::kAnalytic
                : !o.model.empty() ? sessions::ScorerKind::kOnnx
                                   : sessions::ScorerKind::kPredictions;
  spec.scene = o.scene;
  scorer.model = o.model;
  scorer.predictions = o.predictions;
  scorer.prediction_outputs = scorer.network.output;  // --outputs says it for both
  spec.depth = o.depth;
  if (!o.bins_file.empty()) scorer.analytic.bins = exporting::read_metric_bins(o.bins_file);
  Manifest manifest("score", recorded_options(command), spec.seed);
  const exporting::ScoreSummary summary = exporting::run_score_job(o.grasps, spec, o.out, manifest);
  if (o.json) {
    nlohmann::json report = summary.qualities.to_json();
    report["out"] = o.out;
    std::cout << report.dump(2) << "\n";
    return 0;
  }
  std::cerr << "graspscope: scored " << summary.qualities.grasps << " grasps from " << o.grasps
            << " (" << summary.scorer["kind"].get<std::string>() << "), mean expected quality "
            << summary.qualities.mean_expected_quality << ", into " << o.out << "\n";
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
  add_out_option(*cmd, options->out);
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

  auto schema =
      std::make_shared<SchemaOptions>(*cmd, std::map<std::string, std::string>{}, "Analytic: ");
  schema->declare([&](sessions::OptionVisitor& v) { visit_analytic(v, options->spec.scorer); });
  cmd->add_option("--bins-file", options->bins_file,
                  "Analytic: the edges of a saved binning: `bins --json` output or an audit.json")
      ->excludes(schema->option("bins"));
  add_seed_option(*cmd, options->spec.seed, "Analytic: seed of the perturbations");
  cmd->add_option("--depth", options->depth,
                  "Network: the depth image the grasps were sampled on (default: depth.npy "
                  "beside GRASPS.json)");
  cmd->add_option("--depth-scale", options->spec.depth_scale,
                  "Metres per unit of a uint16 depth image (0.001: millimetres)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  auto network =
      std::make_shared<SchemaOptions>(*cmd, std::map<std::string, std::string>{}, "Network: ");
  network->declare([&](sessions::OptionVisitor& v) {
    sessions::visit_network(v, options->spec.scorer.network);
  });
  add_json_flag(*cmd, options->json);
  add_threads_option(*cmd);
  cmd->callback([options, schema, network, cmd, &action] {
    schema->apply([&](sessions::OptionVisitor& v) { visit_analytic(v, options->spec.scorer); });
    network->apply([&](sessions::OptionVisitor& v) {
      sessions::visit_network(v, options->spec.scorer.network);
    });
    action = [options, cmd] { return run(*options, *cmd); };
  });
}

}  // namespace graspscope::app
