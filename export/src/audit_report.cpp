#include "graspscope/export/audit_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/core/npz.hpp"
#include "graspscope/export/binning_json.hpp"
#include "graspscope/overlays/crop_montage.hpp"
#include "graspscope/overlays/label_figures.hpp"
#include "html_page.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;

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
  return {{"schema", "graspscope.audit/1"},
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
}

std::vector<fs::path> write_label_shards(const sessions::AuditResult& a,
                                         const sessions::AuditOptions& o, const fs::path& dataset) {
  const sessions::Binning& binning = a.method(o.bins.method).binning;
  const std::string field = label_field(o.bins.method);
  // All shards or none: a dataset with labels for some shards reads as damaged.
  StagedFiles staged;
  std::vector<fs::path> written;
  std::size_t row = 0;
  for (const auto& [number, rows] : a.shards) {
    std::vector<std::int32_t> labels(rows);
    for (std::size_t i = 0; i < rows; ++i, ++row)
      labels[i] = binning.label_of(a.metric[row], a.collided[row] != 0);
    char name[160];
    std::snprintf(name, sizeof name, "%s_%05d.npz", field.c_str(), number);
    const fs::path path = dataset / "tensors" / name;
    write_npz(staged.stage(path), {{"arr_0", make_npy(NpyType::kInt32, {rows}, labels.data())}});
    written.push_back(path);
  }
  staged.commit();
  return written;
}

namespace {

void write_class_samples(const sessions::AuditResult& a, const sessions::AuditOptions& o,
                         const fs::path& png) {
  const sessions::Binning& binning = a.method(o.bins.method).binning;
  std::vector<cv::Mat> crops;
  std::vector<std::string> captions;
  const int columns = std::max(o.samples_per_class, 1);
  for (const auto& s : a.samples) {
    char caption[64];
    std::snprintf(caption, sizeof caption, "class %d (%.1f)", s.label,
                  binning.class_values[s.label]);
    for (int k = 0; k < columns; ++k) {
      const bool have = k < static_cast<int>(s.images.size());
      crops.push_back(have ? s.images[k] : cv::Mat());
      std::string text;
      if (have && k == 0) text = caption;
      if (have && k > 0) text.append("#").append(std::to_string(s.rows[k]));
      captions.push_back(text);
    }
  }
  overlays::CropMontageOptions montage;
  montage.columns = columns;
  overlays::write_crop_montage(crops, captions,
                               std::string("random samples per class, ") +
                                   sessions::bin_method_name(o.bins.method) + ", one row a class",
                               montage, png);
}

std::string report_html(const nlohmann::json& j, const std::vector<std::string>& figures) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>graspscope audit</title>\n"
       "<style>body{font-family:'DejaVu Sans',sans-serif;margin:2em;max-width:70em}"
       "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:"
       "0.2em 0.6em;text-align:right}th{background:#eee}td.l,th.l{text-align:left}"
       ".warn{color:#b00}</style></head><body>\n";
  h << "<h1>Dataset audit</h1>\n<p>" << html_escape(j["dataset"].get<std::string>()) << ": "
    << j["count"] << " datapoints in " << j["shards"] << " shards; metric <b>"
    << html_escape(j["metric"].get<std::string>()) << "</b>: " << j["collisions"] << " collisions ("
    << html_escape(j["collisions_from"].get<std::string>()) << "), " << j["positives"]
    << " positives (metric &gt; " << j["threshold"] << "), " << j["nonfinite"]
    << " non-finite.</p>\n";
  if (!j["damaged"].empty()) {
    h << "<h2 class=\"warn\">Damaged shards (" << j["damaged"].size()
      << ", skipped)</h2>\n<table><tr><th>shard</th><th class=\"l\">file</th><th "
         "class=\"l\">reason</th></tr>\n";
    for (const auto& d : j["damaged"])
      h << "<tr><td>" << d["shard"] << "</td><td class=\"l\">"
        << html_escape(d["file"].get<std::string>()) << "</td><td class=\"l\">"
        << html_escape(d["reason"].get<std::string>()) << "</td></tr>\n";
    h << "</table>\n";
  }
  h << "<h2>Binning methods</h2>\n<table><tr><th class=\"l\">method</th><th class=\"l\">edges"
       "</th><th class=\"l\">counts</th><th>GVF</th><th>near an edge</th><th>labels changed "
       "on resamples</th></tr>\n";
  for (const auto& [name, m] : j["methods"].items()) {
    std::string edges, counts;
    char cell[32];
    for (const auto& e : m["edges"]) {
      std::snprintf(cell, sizeof cell, "%.4g", e.get<double>());
      edges += (edges.empty() ? "" : ", ") + std::string(cell);
    }
    for (const auto& c : m["counts"]) counts += (counts.empty() ? "" : ", ") + c.dump();
    const auto& s = m["stability"];
    std::snprintf(cell, sizeof cell, "%.4f", m["gvf"].get<double>());
    h << "<tr><td class=\"l\">" << name << "</td><td class=\"l\">" << edges
      << "</td><td class=\"l\">" << counts << "</td><td>" << cell << "</td>";
    std::snprintf(cell, sizeof cell, "%.2f %%", 100 * s["share_near_edges"].get<double>());
    h << "<td>" << cell << "</td>";
    std::snprintf(cell, sizeof cell, "%.2f %%", 100 * s["label_change"].get<double>());
    h << "<td>" << cell << "</td></tr>\n";
  }
  h << "</table>\n";
  const auto& shuffle = j["shuffle"];
  h << "<h2>Shuffle check</h2>\n<p>";
  if (shuffle["measured"].get<bool>()) {
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.3f", shuffle["ratio"].get<double>());
    h << "Consecutive images within a shard differ by " << shuffle["consecutive"]
      << " m on average, random pairs by " << shuffle["random"] << " m: ratio " << ratio
      << (shuffle["flagged"].get<bool>()
              ? " <b class=\"warn\">(consecutive images are alike: the data look unshuffled)</b>"
              : " (no sign of unshuffled data)");
  } else {
    h << "Not measured (no " << html_escape(shuffle["image_field"].get<std::string>())
      << " field).";
  }
  h << "</p>\n<h2>Figures</h2>\n";
  for (const std::string& f : figures)
    h << "<p><img src=\"" << f << "\" alt=\"" << f << "\" style=\"max-width:100%\"></p>\n";
  h << "<p>Numbers: <a href=\"audit.json\">audit.json</a>.</p>\n</body></html>\n";
  return h.str();
}

}  // namespace

void write_audit_folder(const sessions::AuditResult& a, const sessions::AuditOptions& o,
                        const fs::path& dataset, const std::vector<fs::path>& labels,
                        const fs::path& out, Manifest& manifest) {
  nlohmann::json j = audit_json(a, o, dataset);
  nlohmann::json written = nlohmann::json::array();
  for (const auto& l : labels) written.push_back(l.string());
  j["labels_written"] = written;
  write_json_file(out / "audit.json", j);
  manifest.add("audit.json", "counts, fields, damage, every binning method, shuffle check");
  std::vector<std::string> figures;
  // The metric of the grasps not in collision, with the threshold (thesis Figure 3.3) and with
  // every method's edges (Figure 3.8), and the grasps per class of every method.
  overlays::MetricHistogram histogram;
  histogram.metric = o.metric;
  for (std::size_t i = 0; i < a.metric.size(); ++i)
    if (std::isfinite(a.metric[i]) && !a.collided[i]) histogram.values.push_back(a.metric[i]);
  histogram.collisions = a.collisions;
  histogram.threshold = o.bins.threshold;
  overlays::ClassCounts counts;
  counts.classes = overlays::class_value_labels(o.bins.classes);
  for (const auto& m : a.methods) {
    if (m.binning.method == sessions::BinMethod::kThreshold) continue;
    const std::string name = sessions::bin_method_name(m.binning.method);
    counts.methods.push_back({name, {m.binning.counts.begin(), m.binning.counts.end()}});
    histogram.edge_sets.push_back({name, m.binning.edges});
  }
  if (!histogram.values.empty()) {
    overlays::MetricHistogram plain = histogram;
    plain.edge_sets.clear();
    overlays::write_metric_histogram(plain, out / "metric_histogram.png");
    overlays::write_metric_histogram(histogram, out / "method_edges.png");
    manifest.add("metric_histogram.png", "the metric of the grasps not in collision, threshold");
    manifest.add("method_edges.png", "the same with each binning method's edges");
    figures.insert(figures.end(), {"metric_histogram.png", "method_edges.png"});
  }
  counts.log_y = true;  // collisions dwarf the other classes
  overlays::write_class_counts(counts, out / "class_counts.png");
  manifest.add("class_counts.png", "grasps per class of each binning method");
  figures.push_back("class_counts.png");
  if (!a.samples.empty()) {
    write_class_samples(a, o, out / "class_samples.png");
    manifest.add("class_samples.png", "random samples of each class (labels method)");
    figures.push_back("class_samples.png");
  }
  write_file_atomically(out / "report.html", report_html(j, figures));
  manifest.add("report.html", "the audit as a page, with the figures");
}

}  // namespace graspscope::exporting
