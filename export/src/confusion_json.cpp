#include "confusion_json.hpp"

#include <cstdio>
#include <optional>

#include "graspscope/sessions/grasp_quality.hpp"

namespace graspscope::exporting {
namespace {

// An undefined metric is null, as NaN has no JSON form; its warning says why.
nlohmann::json value_or_null(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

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
                      {"accuracy", value_or_null(m.accuracy)},
                      {"mae", value_or_null(m.mae)},
                      {"off_by_one", value_or_null(m.off_by_one)},
                      {"qwk", value_or_null(m.qwk)},
                      {"kappa_linear", value_or_null(m.kappa_linear)},
                      {"per_class", per_class},
                      {"difference_counts", m.difference_counts},
                      {"warnings", m.warnings}};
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
