#include "graspscope/export/confusion_report.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>

#include "confusion_json.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/overlays/confusion_figure.hpp"
#include "graspscope/overlays/crop_montage.hpp"
#include "graspscope/sessions/tensor_dataset_reader.hpp"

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
    const int h = a.shape.size() > 1 ? static_cast<int>(a.shape[1]) : 1;
    const int w = a.shape.size() > 2 ? static_cast<int>(a.shape[2]) : 1;
    const std::size_t size = rows ? a.element_count() / rows : 0;
    std::vector<double> values;
    for (std::size_t id : wanted) {
      if (id < first || id >= first + rows) continue;
      if (values.empty()) values = npy_as_doubles(a);
      cv::Mat image(h, w, CV_32FC1);
      const std::size_t channels = size / static_cast<std::size_t>(h * w);
      for (int p = 0; p < h * w; ++p)
        image.at<float>(p / w, p % w) =
            static_cast<float>(values[(id - first) * size + p * channels]);
      images[id] = image;
    }
    first += rows;
  }
  for (std::size_t id : wanted)
    if (!images.count(id))
      throw_file_error(dir, "has " + std::to_string(first) + " datapoints; sample id " +
                                std::to_string(id) + " is not one of them");
  return images;
}

// An undefined (0/0) metric reads "undefined", not a number that looks measured.
std::string shown(const std::optional<double>& v) {
  if (!v) return "undefined";
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", *v);
  return text;
}

std::string report_html(const std::vector<EvaluatedModel>& models, const std::string& figure,
                        const std::string& differences, bool cells) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>graspscope confusion"
       "</title>\n<style>body{font-family:'DejaVu Sans',sans-serif;margin:2em;max-width:75em}"
       "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:0.2em "
       "0.6em;text-align:right}th{background:#eee}</style></head><body>\n<h1>Confusion</h1>\n";
  h << "<p><img src=\"" << figure << "\" alt=\"confusion matrix\" style=\"max-width:100%\"></p>\n";
  for (const EvaluatedModel& m : models) {
    const sessions::ConfusionMetrics& c = m.metrics;
    char line[256];
    h << "<h2>" << (m.name.empty() ? "Model" : m.name) << "</h2>\n<p>" << c.samples
      << " samples: accuracy " << shown(c.accuracy) << ", MAE " << shown(c.mae)
      << " bins, off-by-one " << shown(c.off_by_one) << ", QWK " << shown(c.qwk)
      << ", linear kappa " << shown(c.kappa_linear) << "</p>\n";
    if (!c.warnings.empty()) {
      h << "<p>Warnings:</p>\n<ul>";
      for (const std::string& w : c.warnings) h << "<li>" << w << "</li>";
      h << "</ul>\n";
    }
    h << "<table><tr><th>true \\ predicted</th>";
    for (int q = 0; q < c.classes; ++q) h << "<th>" << q << "</th>";
    h << "<th>recall</th></tr>\n";
    for (int t = 0; t < c.classes; ++t) {
      h << "<tr><th>" << t << "</th>";
      for (int q = 0; q < c.classes; ++q) {
        const std::size_t n = c.counts[t][q];
        h << "<td>";
        if (cells && &m == &models.front() && n > 0)
          h << "<a href=\"" << cell_name(t, q) << "\">" << n << "</a>";
        else
          h << n;
        h << "</td>";
      }
      std::snprintf(line, sizeof line, "%.3f", c.per_class[t].recall);
      h << "<td>" << line << "</td></tr>\n";
    }
    h << "<tr><th>precision</th>";
    for (int q = 0; q < c.classes; ++q) {
      std::snprintf(line, sizeof line, "%.3f", c.per_class[q].precision);
      h << "<td>" << line << "</td>";
    }
    h << "<td></td></tr></table>\n";
  }
  h << "<p><img src=\"" << differences << "\" alt=\"spread\" style=\"max-width:100%\"></p>\n"
    << "<p>Numbers: <a href=\"metrics.json\">metrics.json</a>.</p>\n</body></html>\n";
  return h.str();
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

  write_json_file(out / "metrics.json", confusion_report_json(models));
  manifest.add("metrics.json", "confusion matrices and ordinal metrics");
  std::vector<overlays::ConfusionPanel> panels;
  std::vector<overlays::DifferenceSeries> spread;
  for (const EvaluatedModel& m : models) {
    panels.push_back({m.name, m.metrics.counts, m.metrics.accuracy, m.metrics.mae, m.metrics.qwk});
    spread.push_back({m.name, m.metrics.difference_counts});
  }
  overlays::ConfusionFigureOptions figure;
  figure.dpi = o.dpi;
  const std::string heatmap = "confusion" + o.figure_extension;
  const std::string differences = "differences" + o.figure_extension;
  overlays::write_confusion_figure(panels, figure, out / heatmap);
  manifest.add(heatmap, "annotated confusion heatmap (thesis Figure 4.11)");
  overlays::write_difference_figure(spread, out / differences, o.dpi);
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
  write_file_atomically(out / "report.html",
                        report_html(models, heatmap, differences, o.dataset.has_value()));
  manifest.add("report.html", "the metrics and figures, each cell linked to its samples");
}

}  // namespace graspscope::exporting
