#include "graspscope/export/binning_json.hpp"

#include <cmath>

#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"

namespace graspscope::exporting {

nlohmann::json binning_json(const sessions::Binning& b) {
  nlohmann::json means = nlohmann::json::array();
  for (double m : b.means) means.push_back(std::isfinite(m) ? nlohmann::json(m) : nullptr);
  return {{"method", sessions::bin_method_name(b.method)},
          {"classes", b.classes},
          {"edges", b.edges},
          {"counts", b.counts},
          {"means", means},
          {"wss", b.within_ss},
          {"gvf", b.gvf},
          {"class_values", b.class_values},
          {"nonfinite", b.nonfinite},
          {"classes_possible", b.classes_possible},
          {"warnings", b.warnings}};
}

nlohmann::json edge_stability_json(const sessions::EdgeStability& s) {
  return {{"tolerance", s.tolerance},       {"share_near_edges", s.share_near_edges},
          {"bootstraps", s.bootstraps},     {"sample_size", s.sample_size},
          {"label_change", s.label_change}, {"label_change_max", s.label_change_max}};
}

sessions::MetricBins read_metric_bins(const std::filesystem::path& path) {
  const nlohmann::json j = read_json_file(path);
  nlohmann::json binning;
  if (j.is_object() && j.contains("edges") && j.contains("method")) {
    binning = j;
  } else if (j.is_object() && j.value("schema", "") == "graspscope.audit/1") {
    binning = j["methods"][j["labels_method"].get<std::string>()];
  } else {
    throw_file_error(path, "holds no bin edges (expected `bins --json` output or an audit.json)");
  }
  if (binning.value("method", "") == "threshold")
    throw_file_error(path, "a threshold makes two classes, not quality bins for a scorer");
  sessions::MetricBins bins;
  for (const auto& e : binning["edges"]) {
    if (!e.is_number()) throw_file_error(path, "edges must be numbers");
    bins.edges.push_back(e.get<double>());
  }
  bins.validate(path.string());
  return bins;
}

}  // namespace graspscope::exporting
