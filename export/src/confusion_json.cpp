#include "confusion_json.hpp"

#include <cstdio>

#include "graspscope/sessions/grasp_quality.hpp"

namespace graspscope::exporting {

nlohmann::json confusion_json(const sessions::ConfusionMetrics& m) {
  nlohmann::json names = nlohmann::json::array();
  for (double z : sessions::class_values(m.classes)) {
    char text[16];
    std::snprintf(text, sizeof text, "%.1f", z);
    names.push_back(text);
  }
  nlohmann::json per_class = nlohmann::json::array();
  for (const sessions::ClassScores& s : m.per_class)
    per_class.push_back(
        {{"precision", s.precision}, {"recall", s.recall}, {"f1", s.f1}, {"support", s.support}});
  nlohmann::json j = {{"samples", m.samples},
                      {"classes", m.classes},
                      {"names", names},
                      {"matrix", m.counts},
                      {"row_normalised", m.row_normalised},
                      {"column_normalised", m.column_normalised},
                      {"accuracy", m.accuracy},
                      {"mae", m.mae},
                      {"off_by_one", m.off_by_one},
                      {"qwk", m.qwk},
                      {"kappa_linear", m.kappa_linear},
                      {"per_class", per_class},
                      {"difference_counts", m.difference_counts}};
  if (!m.calibration.empty()) {
    nlohmann::json bins = nlohmann::json::array();
    for (const sessions::CalibrationBin& b : m.calibration)
      bins.push_back({{"lo", b.lo},
                      {"hi", b.hi},
                      {"count", b.count},
                      {"mean_expected", b.mean_expected},
                      {"mean_true_value", b.mean_true_value}});
    j["calibration"] = {{"bins", bins}, {"error", m.calibration_error}};
  }
  return j;
}

}  // namespace graspscope::exporting
