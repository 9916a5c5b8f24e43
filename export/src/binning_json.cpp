#include "graspscope/export/binning_json.hpp"

#include <cmath>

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
          {"nonfinite", b.nonfinite}};
}

nlohmann::json edge_stability_json(const sessions::EdgeStability& s) {
  return {{"tolerance", s.tolerance},       {"share_near_edges", s.share_near_edges},
          {"bootstraps", s.bootstraps},     {"sample_size", s.sample_size},
          {"label_change", s.label_change}, {"label_change_max", s.label_change_max}};
}

}  // namespace graspscope::exporting
