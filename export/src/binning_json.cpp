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
  auto text = [](const nlohmann::json& object, const char* key) {
    const auto it = object.find(key);
    return it != object.end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  const nlohmann::json* binning = nullptr;
  if (j.is_object() && j.contains("edges") && j.contains("method")) {
    binning = &j;
  } else if (j.is_object() && text(j, "schema") == "graspscope.audit/1") {
    const auto methods = j.find("methods");
    const std::string method = text(j, "labels_method");
    if (methods == j.end() || !methods->is_object() || !methods->contains(method) ||
        !(*methods)[method].is_object())
      throw_file_error(path, "audit.json: methods holds no entry for its labels_method");
    binning = &(*methods)[method];
  } else {
    throw_file_error(path, "holds no bin edges (expected `bins --json` output or an audit.json)");
  }
  if (text(*binning, "method") == "threshold")
    throw_file_error(path, "a threshold makes two classes, not quality bins for a scorer");
  const auto edges = binning->find("edges");
  if (edges == binning->end() || !edges->is_array())
    throw_file_error(path, "edges must be a list of numbers");
  sessions::MetricBins bins;
  for (const auto& e : *edges) {
    if (!e.is_number()) throw_file_error(path, "edges must be numbers");
    bins.edges.push_back(e.get<double>());
  }
  bins.validate(path.string());
  return bins;
}

}  // namespace graspscope::exporting
