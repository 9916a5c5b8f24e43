// graspscope confusion --truth T --pred P: the confusion matrix of a binned grasp-quality model
// with its ordinal metrics (accuracy, MAE in bins, off-by-one, quadratic and linear kappa),
// per-class precision, recall and F1, and with probabilities the calibration of E.
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/manifest.hpp"
#include "graspscope/core/numeric_file.hpp"
#include "graspscope/export/class_predictions_file.hpp"
#include "graspscope/export/confusion_report.hpp"
#include "graspscope/sessions/confusion_metrics.hpp"
#include "scene_options.hpp"
#include "shared_options.hpp"

namespace graspscope::app {
namespace {

struct ConfusionOptions {
  std::string truth, pred, pred2, out, ids, dataset;
  std::vector<std::string> names;
  std::optional<int> classes;
  std::string format = "png";
  double dpi = 100;
  bool json = false;
};

// An undefined (0/0) metric prints "undefined", not a number that looks measured.
std::string shown(const std::optional<double>& v) {
  if (!v) return "undefined";
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", *v);
  return text;
}

int run(ConfusionOptions& o, const CLI::App& command) {
  std::vector<std::string> preds = {o.pred};
  if (!o.pred2.empty()) preds.push_back(o.pred2);
  if (!o.names.empty() && o.names.size() != preds.size())
    throw Error("--names needs one name per model (" + std::to_string(preds.size()) + ")");
  if (!o.dataset.empty() && o.ids.empty()) throw Error("--dataset needs --ids");
  std::vector<exporting::EvaluatedModel> models;
  for (std::size_t i = 0; i < preds.size(); ++i) {
    exporting::EvaluatedModel m;
    m.name = o.names.empty() ? (preds.size() > 1 ? std::filesystem::path(preds[i]).stem().string()
                                                 : std::string())
                             : o.names[i];
    m.predictions = exporting::read_class_predictions(o.truth, preds[i], o.classes);
    if (i > 0 && m.predictions.classes != models.front().predictions.classes)
      throw_file_error(preds[i], "has " + std::to_string(m.predictions.classes) +
                                     " classes, the first model " +
                                     std::to_string(models.front().predictions.classes));
    m.metrics = sessions::confusion_metrics(m.predictions);
    for (const std::string& w : m.metrics.warnings)
      std::cerr << "graspscope: warning: " << (m.name.empty() ? "" : m.name + ": ") << w << "\n";
    models.push_back(std::move(m));
  }
  const nlohmann::json j = exporting::confusion_report_json(models);
  if (!o.out.empty()) {
    exporting::ConfusionReportOptions report;
    report.figure_extension = "." + o.format;
    report.dpi = o.dpi;
    if (!o.ids.empty()) report.ids = read_numeric_values(o.ids);
    if (!o.dataset.empty()) report.dataset = o.dataset;
    Manifest manifest("confusion", recorded_options(command), std::nullopt);
    exporting::write_confusion_folder(models, report, o.out, manifest);
    manifest.write(o.out);
  }
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  for (const exporting::EvaluatedModel& model : models) {
    const sessions::ConfusionMetrics& m = model.metrics;
    if (!model.name.empty()) std::printf("%s:\n", model.name.c_str());
    std::printf(
        "%zu samples, %d classes: accuracy %s, MAE %s bins, off-by-one %s, QWK %s, linear kappa "
        "%s\n",
        m.samples, m.classes, shown(m.accuracy).c_str(), shown(m.mae).c_str(),
        shown(m.off_by_one).c_str(), shown(m.qwk).c_str(), shown(m.kappa_linear).c_str());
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
  }
  if (!o.out.empty()) std::printf("report: %s/report.html\n", o.out.c_str());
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
  cmd->add_option("--pred2", options->pred2,
                  "A second model's predictions, drawn beside the first");
  cmd->add_option("--names", options->names, "The models' names, e.g. GUDNT,GUANT")->delimiter(',');
  cmd->add_option("--ids", options->ids,
                  "Per sample, its datapoint index in --dataset (for the cell montages)");
  cmd->add_option("--dataset", options->dataset,
                  "The Dex-Net tensor dataset the samples come from: --out shows each cell's "
                  "samples");
  add_out_option(*cmd, options->out,
                 "Write metrics.json, confusion and differences figures and report.html here")
      ->required(false);
  cmd->add_option("--format", options->format, "Figure format")
      ->capture_default_str()
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  cmd->add_option("--dpi", options->dpi, "Resolution of PNG figures")
      ->capture_default_str()
      ->check(CLI::Range(10.0, 1200.0));
  add_json_flag(*cmd, options->json, "Print the metrics as JSON");
  cmd->callback(
      [options, cmd, &action] { action = [options, cmd] { return run(*options, *cmd); }; });
}

}  // namespace graspscope::app
