// graspscope confusion --truth T --pred P: the confusion matrix of a binned grasp-quality model
// with its ordinal metrics (accuracy, MAE in bins, off-by-one, quadratic and linear kappa),
// per-class precision, recall and F1, and with probabilities the calibration of E.
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/core/manifest.hpp"
#include "graspscope/export/class_predictions_file.hpp"
#include "graspscope/export/confusion_json.hpp"
#include "scene_options.hpp"

namespace graspscope::app {
namespace {

struct ConfusionOptions {
  std::string truth, pred, out;
  std::optional<int> classes;
  bool json = false;
};

int run(ConfusionOptions& o, const CLI::App& command) {
  const exporting::ClassPredictions p =
      exporting::read_class_predictions(o.truth, o.pred, o.classes);
  const exporting::ConfusionMetrics m = exporting::confusion_metrics(p);
  const nlohmann::json j = exporting::confusion_json(m);
  if (!o.out.empty()) {
    Manifest manifest("confusion", recorded_options(command), std::nullopt);
    write_json_file(std::filesystem::path(o.out) / "metrics.json", j);
    manifest.add("metrics.json", "confusion matrix and ordinal metrics");
    manifest.write(o.out);
  }
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf(
      "%zu samples, %d classes: accuracy %.4f, MAE %.4f bins, off-by-one %.4f, "
      "QWK %.4f, linear kappa %.4f\n",
      m.samples, m.classes, m.accuracy, m.mae, m.off_by_one, m.qwk, m.kappa_linear);
  std::printf("  true \\ predicted");
  for (int c = 0; c < m.classes; ++c) std::printf(" %7d", c);
  std::printf("   recall\n");
  for (int t = 0; t < m.classes; ++t) {
    std::printf("  %16d", t);
    for (int c = 0; c < m.classes; ++c) std::printf(" %7zu", m.counts[t][c]);
    std::printf("   %.4f\n", m.per_class[t].recall);
  }
  std::printf("  %16s", "precision");
  for (int c = 0; c < m.classes; ++c) std::printf(" %7.4f", m.per_class[c].precision);
  std::printf("\n");
  if (!m.calibration.empty())
    std::printf("  calibration: mean |E - true value| over 10 bins of E: %.4f\n",
                m.calibration_error);
  return 0;
}

}  // namespace

void add_confusion_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<ConfusionOptions>();
  CLI::App* cmd = app.add_subcommand(
      "confusion",
      "Confusion matrix and ordinal metrics of a binned grasp-quality model: counts, row- and "
      "column-normalised matrices, accuracy, MAE in bins, off-by-one accuracy, quadratic- and "
      "linear-weighted Cohen's kappa, per-class precision, recall, F1 and support (as "
      "scikit-learn computes them), and with per-class probabilities or logits the calibration "
      "of the expected quality E against the true class's value.");
  cmd->add_option("--truth", options->truth, "True class ids: .npy, .npz, .csv or .txt")
      ->required();
  cmd->add_option("--pred", options->pred,
                  "Predicted class ids, or one row of K probabilities or logits per sample")
      ->required();
  cmd->add_option("--classes", options->classes, "K (default: the predictions' row width, else 6)")
      ->check(CLI::Range(2, 64));
  cmd->add_option("--out", options->out, "Write metrics.json here");
  cmd->add_flag("--json", options->json, "Print the metrics as JSON");
  cmd->callback(
      [options, cmd, &action] { action = [options, cmd] { return run(*options, *cmd); }; });
}

}  // namespace graspscope::app
