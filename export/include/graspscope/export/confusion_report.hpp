// The output folder of `confusion`: metrics.json, the annotated confusion heatmap (one panel per
// model on one colour scale), the spread of predicted - true, and with sample ids and a Dex-Net
// tensor dataset a montage of the samples in every cell (cells/true_T_pred_P.png), embedded in
// each cell of report.html with the figures (the page shows them with no file beside it).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/core/manifest.hpp"
#include "graspscope/export/export.hpp"
#include "graspscope/sessions/confusion_metrics.hpp"

namespace graspscope::exporting {

struct EvaluatedModel {
  std::string name;  // may be empty for a single model
  sessions::ClassPredictions predictions;
  sessions::ConfusionMetrics metrics;
};

struct ConfusionReportOptions {
  std::string figure_extension = ".png";  // .png, .svg or .pdf
  double dpi = 100;
  std::vector<double> ids;                       // per sample: its datapoint index in the dataset
  std::optional<std::filesystem::path> dataset;  // with ids: cell montages of its images
  std::string image_field = "depth_ims_tf_table";
  int samples_per_cell = 16;
};

// One model: its metrics; two or more: {"models": [{"name", ...}]}.
GRASPSCOPE_EXPORT_API nlohmann::json confusion_report_json(
    const std::vector<EvaluatedModel>& models);

// Errors name the dataset when ids point past it or it lacks the image field.
GRASPSCOPE_EXPORT_API void write_confusion_folder(const std::vector<EvaluatedModel>& models,
                                                  const ConfusionReportOptions& options,
                                                  const std::filesystem::path& out,
                                                  Manifest& manifest);

}  // namespace graspscope::exporting
