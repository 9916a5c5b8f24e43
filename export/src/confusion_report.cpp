#include "graspscope/export/confusion_report.hpp"

#include <cmath>
#include <cstdio>
#include <map>

#include "confusion_json.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/export/confusion_samples_file.hpp"
#include "graspscope/export/dataset_figures.hpp"
#include "graspscope/export/viewer_data.hpp"
#include "graspscope/export/viewer_page.hpp"
#include "graspscope/overlays/crop_montage.hpp"
#include "graspscope/sessions/datapoint_image.hpp"
#include "graspscope/sessions/tensor_dataset_reader.hpp"
#include "html_page.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;
namespace {

std::string cell_name(int t, int p) {
  std::string name = "cells/true_";
  return name.append(std::to_string(t)).append("_pred_").append(std::to_string(p)).append(".png");
}

// The dataset's images at the given datapoint indices, read shard by shard.
std::map<std::size_t, cv::Mat> dataset_images(const fs::path& dir, const std::string& field,
                                              const std::vector<std::size_t>& wanted) {
  sessions::TensorDatasetReader reader(dir);
  if (!reader.has_field(field)) throw_file_error(dir, "has no field '" + field + "' to show");
  std::map<std::size_t, cv::Mat> images;
  std::size_t first = 0;
  for (const auto& shard : reader.shards()) {
    const auto loaded = reader.load(shard, {field});
    if (loaded.damaged_file) throw_file_error(*loaded.damaged_file, loaded.damage);
    const NpyArray& a = loaded.arrays.at(field);
    const std::size_t rows = loaded.rows;
    for (std::size_t id : wanted)
      if (id >= first && id < first + rows)
        images[id] = sessions::datapoint_image(a, id - first, reader.file(shard, field).string());
    first += rows;
  }
  for (std::size_t id : wanted)
    if (!images.count(id))
      throw_file_error(dir, "has " + std::to_string(first) + " datapoints; sample id " +
                                std::to_string(id) + " is not one of them");
  return images;
}

// report.html: the viewer's confusion page with every answer it asks for embedded: the models'
// metrics, the figures, and every cell of every model (its first 60 samples, and for the first
// model the cell's montage when there is one).
std::string report_page(const std::vector<EvaluatedModel>& models, const ConfusionSamples& samples,
                        const fs::path& out, const std::vector<ViewFigure>& figures,
                        bool montages) {
  const std::string run = std::string("runs/") + kReportRunId;
  nlohmann::json list = nlohmann::json::array();
  for (const EvaluatedModel& m : models) {
    nlohmann::json j = confusion_json(m.metrics);
    j["name"] = m.name;
    list.push_back(std::move(j));
  }
  nlohmann::json answers = {{run + "/confusion",
                             {{"id", kReportRunId},
                              {"name", "report"},
                              {"models", std::move(list)},
                              {"has_samples", true},
                              {"dataset_id", nullptr},
                              {"figures", figures_json(figures)}}}};
  const int k = samples.classes;
  for (std::size_t model = 0; model < models.size(); ++model)
    for (int t = 0; t < k; ++t)
      for (int p = 0; p < k; ++p) {
        nlohmann::json cell = confusion_cell_json(samples, model, t, p, 0, 60);
        if (montages && model == 0 && fs::exists(out / cell_name(t, p)))
          cell["montage"] = figure_data_uri(out / cell_name(t, p));
        // The path the page asks for, its parameters in the page's order.
        answers[run + "/cell?model=" + std::to_string(model) + "&truth=" + std::to_string(t) +
                "&pred=" + std::to_string(p) + "&per_page=60"] = std::move(cell);
      }
  return report_viewer_page("graspscope confusion", answers,
                            std::string("confusion/") + kReportRunId);
}

}  // namespace

nlohmann::json confusion_report_json(const std::vector<EvaluatedModel>& models) {
  if (models.size() == 1) return confusion_json(models.front().metrics);
  nlohmann::json list = nlohmann::json::array();
  for (const EvaluatedModel& m : models) {
    nlohmann::json j = confusion_json(m.metrics);
    j["name"] = m.name;
    list.push_back(j);
  }
  return {{"models", list}};
}

void write_confusion_folder(const std::vector<EvaluatedModel>& models,
                            const ConfusionReportOptions& o, const fs::path& out,
                            Manifest& manifest) {
  GS_CHECK(!models.empty(), "at least one model");
  // Read everything the report needs before the first file is written.
  const sessions::ClassPredictions& first = models.front().predictions;
  std::map<std::pair<int, int>, std::vector<std::size_t>> cells;  // (true, predicted) -> ids
  std::map<std::size_t, cv::Mat> images;
  if (o.dataset) {
    if (o.ids.size() != first.truth.size())
      throw Error("--ids has " + std::to_string(o.ids.size()) + " values for " +
                  std::to_string(first.truth.size()) + " samples");
    std::vector<std::size_t> wanted;
    for (std::size_t s = 0; s < first.truth.size(); ++s) {
      const double id = o.ids[s];
      if (!std::isfinite(id) || id < 0 || id != std::floor(id))
        throw Error("--ids: value " + std::to_string(s) + " is not a datapoint index");
      auto& list = cells[{first.truth[s], first.predicted[s]}];
      if (static_cast<int>(list.size()) < o.samples_per_cell) {
        list.push_back(static_cast<std::size_t>(id));
        wanted.push_back(static_cast<std::size_t>(id));
      }
    }
    images = dataset_images(*o.dataset, o.image_field, wanted);
  }

  const nlohmann::json metrics = confusion_report_json(models);
  write_json_file(out / "metrics.json", metrics);
  manifest.add("metrics.json", "confusion matrices and ordinal metrics");
  std::vector<sessions::ClassPredictions> predictions;
  for (const EvaluatedModel& m : models) predictions.push_back(m.predictions);
  const ConfusionSamples samples = confusion_samples(predictions, o.ids, o.dataset);
  write_confusion_samples(samples, out / "samples.npz");
  manifest.add("samples.npz",
               "each sample's truth, predictions and datapoint index (the viewer's)");
  // Drawn from metrics.json as `graspscope figure confusion|differences` redraws them.
  FigureStyle style;
  style.dpi = o.dpi;
  const std::string heatmap = "confusion" + o.figure_extension;
  const std::string differences = "differences" + o.figure_extension;
  write_dataset_figure(DatasetFigure::kConfusion, metrics, out / "metrics.json", style,
                       out / heatmap);
  manifest.add(heatmap, "annotated confusion heatmap (thesis Figure 4.11)");
  write_dataset_figure(DatasetFigure::kDifferences, metrics, out / "metrics.json", style,
                       out / differences);
  manifest.add(differences, "predicted - true bin, the spread around the diagonal");
  if (o.dataset) {
    create_output_folder(out / "cells");
    for (const auto& [cell, ids] : cells) {
      std::vector<cv::Mat> crops;
      std::vector<std::string> captions;
      for (std::size_t id : ids) {
        crops.push_back(images.at(id));
        std::string caption = "#";
        captions.push_back(caption.append(std::to_string(id)));
      }
      overlays::write_crop_montage(
          crops, captions,
          "true bin " + std::to_string(cell.first) + ", predicted " + std::to_string(cell.second),
          {}, out / cell_name(cell.first, cell.second));
    }
    manifest.add("cells/", "samples of each cell of the first model's matrix");
  }
  // A PDF cannot be an <img>: the report then shows the figures' numbers only.
  std::vector<ViewFigure> figures;
  if (o.figure_extension != ".pdf")
    for (const auto& [file, caption] :
         {std::pair{heatmap, std::string("the confusion matrices")},
          std::pair{differences, std::string("predicted - true bin")}})
      figures.push_back({file, caption, figure_data_uri(out / file)});
  write_file_atomically(out / "report.html",
                        report_page(models, samples, out, figures, o.dataset.has_value()));
  manifest.add("report.html", "the confusion in the viewer, offline: each cell's samples");
}

}  // namespace graspscope::exporting
