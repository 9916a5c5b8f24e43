#include "graspscope/export/audit_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/core/npz.hpp"
#include "graspscope/export/binning_json.hpp"
#include "graspscope/export/dataset_figures.hpp"
#include "graspscope/export/label_shards.hpp"
#include "graspscope/export/viewer_data.hpp"
#include "graspscope/export/viewer_page.hpp"
#include "graspscope/overlays/label_figures.hpp"
#include "html_page.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;
namespace {

constexpr int kHistogramBins = 100;  // of the metric histogram

}  // namespace

std::string label_field(sessions::BinMethod method) {
  std::string name = std::string("binned_") + sessions::bin_method_name(method);
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

nlohmann::json audit_json(const sessions::AuditResult& a, const sessions::AuditOptions& o,
                          const fs::path& dataset) {
  nlohmann::json fields = nlohmann::json::object();
  for (const auto& [name, f] : a.fields)
    fields[name] = {{"dtype", std::string(npy_descr(f.type))},
                    {"shape", f.datapoint_shape},
                    {"shards", f.shards},
                    {"count", f.count}};
  nlohmann::json damaged = nlohmann::json::array();
  for (const auto& d : a.damaged)
    damaged.push_back({{"shard", d.shard}, {"file", d.file.string()}, {"reason", d.reason}});
  nlohmann::json methods = nlohmann::json::object();
  for (const auto& m : a.methods) {
    nlohmann::json j = binning_json(m.binning);
    j["stability"] = edge_stability_json(m.stability);
    methods[sessions::bin_method_name(m.binning.method)] = j;
  }
  nlohmann::json j = {
      {"schema", "graspscope.audit/1"},
      {"dataset", dataset.string()},
      {"metric", o.metric},
      {"count", a.count},
      {"shards", a.shards.size()},
      {"collisions", a.collisions},
      {"collisions_from", a.collision_flags ? o.collision_field + " == 0" : "metric == 0"},
      {"positives", a.positives},
      {"threshold", o.bins.threshold},
      {"nonfinite", a.nonfinite},
      {"fields", fields},
      {"damaged", damaged},
      {"methods", methods},
      {"labels_method", sessions::bin_method_name(o.bins.method)},
      {"shuffle",
       {{"measured", a.shuffle.measured},
        {"image_field", o.image_field},
        {"consecutive", a.shuffle.consecutive},
        {"random", a.shuffle.random},
        {"ratio", a.shuffle.ratio},
        {"flagged", a.shuffle.flagged}}}};
  // What the figures are redrawn from (dataset_figures.hpp): the histogram of the metric of the
  // grasps not in collision, and where each class sample lies in the dataset.
  const auto drawn = [&](std::size_t i) { return std::isfinite(a.metric[i]) && !a.collided[i]; };
  std::size_t count = 0;
  for (std::size_t i = 0; i < a.metric.size(); ++i) count += drawn(i);
  std::vector<double> values;
  values.reserve(count);  // a dataset's millions: not twice over, as growing would take
  for (std::size_t i = 0; i < a.metric.size(); ++i)
    if (drawn(i)) values.push_back(a.metric[i]);
  if (!values.empty()) {
    const overlays::MetricBins bins =
        overlays::metric_bins(values, kHistogramBins, false, dataset.string());
    j["histogram"] = {{"edges", bins.edges}, {"counts", bins.counts}};
  }
  if (!a.samples.empty()) {
    std::vector<std::pair<int, std::size_t>> starts;  // a good shard's number, its first row
    std::size_t first = 0;
    for (const auto& [number, rows] : a.shards) starts.emplace_back(number, first), first += rows;
    const sessions::Binning& binning = a.method(o.bins.method).binning;
    nlohmann::json classes = nlohmann::json::array();
    for (const sessions::ClassSamples& c : a.samples) {
      nlohmann::json list = nlohmann::json::array();
      for (const std::size_t row : c.rows) {
        const auto shard = std::prev(std::upper_bound(
            starts.begin(), starts.end(), row,
            [](std::size_t r, const std::pair<int, std::size_t>& s) { return r < s.second; }));
        list.push_back({{"row", row}, {"shard", shard->first}, {"index", row - shard->second}});
      }
      classes.push_back(
          {{"label", c.label}, {"value", binning.class_values[c.label]}, {"samples", list}});
    }
    j["class_samples"] = {{"method", sessions::bin_method_name(o.bins.method)},
                          {"image_field", o.image_field},
                          {"per_class", o.samples_per_class},
                          {"classes", classes}};
  }
  return j;
}

std::vector<fs::path> write_label_shards(const sessions::AuditResult& a,
                                         const sessions::AuditOptions& o, const fs::path& dataset) {
  const sessions::Binning& binning = a.method(o.bins.method).binning;
  std::vector<LabelShard> shards;
  std::size_t row = 0;
  for (const auto& [number, rows] : a.shards) {
    LabelShard shard{number, std::vector<std::int32_t>(rows)};
    for (std::size_t i = 0; i < rows; ++i, ++row)
      shard.labels[i] = binning.label_of(a.metric[row], a.collided[row] != 0);
    shards.push_back(std::move(shard));
  }
  return exporting::write_label_shards(dataset, label_field(o.bins.method), shards);
}

void write_audit_folder(const sessions::AuditResult& a, const sessions::AuditOptions& o,
                        const fs::path& dataset, const std::vector<fs::path>& labels,
                        const fs::path& out, Manifest& manifest) {
  manifest.begin(out);
  nlohmann::json j = audit_json(a, o, dataset);
  nlohmann::json written = nlohmann::json::array();
  for (const auto& l : labels) written.push_back(l.string());
  j["labels_written"] = written;
  write_json_file(out / "audit.json", j);
  manifest.add("audit.json", "counts, fields, damage, every binning method, shuffle check");
  std::vector<std::pair<std::string, std::string>> figures;  // file, caption
  // The metric of the grasps not in collision, with the threshold (thesis Figure 3.3) and with
  // every method's edges (Figure 3.8), the grasps per class of every method and the class
  // samples, drawn from audit.json as `graspscope figure` redraws them.
  const FigureStyle style;
  const fs::path source = out / "audit.json";
  if (j.contains("histogram")) {
    write_dataset_figure(DatasetFigure::kHistogram, j, source, style, out / "metric_histogram.png");
    write_dataset_figure(DatasetFigure::kEdges, j, source, style, out / "method_edges.png");
    manifest.add("metric_histogram.png", "the metric of the grasps not in collision, threshold");
    manifest.add("method_edges.png", "the same with each binning method's edges");
    figures.insert(
        figures.end(),
        {{"metric_histogram.png", "the metric of the grasps not in collision (Figure 3.3)"},
         {"method_edges.png", "each binning method's edges (Figure 3.8)"}});
  }
  write_dataset_figure(DatasetFigure::kCounts, j, source, style, out / "class_counts.png");
  manifest.add("class_counts.png", "grasps per class of each binning method");
  figures.emplace_back("class_counts.png", "grasps per class of each binning method");
  if (j.contains("class_samples")) {
    ClassSampleImages images;
    for (const sessions::ClassSamples& c : a.samples) images.push_back(c.images);
    write_dataset_figure(DatasetFigure::kSamples, j, source, style, out / "class_samples.png",
                         &images);
    manifest.add("class_samples.png", "random samples of each class (labels method)");
    figures.emplace_back("class_samples.png", "random samples of each class");
  }
  // The viewer's audit page with the audit and its figures embedded: one file, opened offline.
  std::vector<ViewFigure> shown;
  for (const auto& [file, caption] : figures)
    shown.push_back({file, caption, figure_data_uri(out / file)});
  const nlohmann::json answer = {{"id", kReportRunId},
                                 {"name", "report"},
                                 {"audit", j},
                                 {"dataset_id", nullptr},
                                 {"figures", figures_json(shown)}};
  write_file_atomically(
      out / "report.html",
      report_viewer_page("graspscope audit",
                         {{std::string("runs/") + kReportRunId + "/audit", answer}},
                         std::string("audit/") + kReportRunId));
  manifest.add("report.html", "the audit in the viewer, offline, with the figures");
}

}  // namespace graspscope::exporting
