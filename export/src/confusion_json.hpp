// Confusion metrics as JSON (metrics.json, `confusion --json`): {"samples", "classes",
// "names" (the class values 0.0 .. 1.0), "matrix", "row_normalised", "column_normalised",
// "accuracy", "mae", "off_by_one", "qwk", "kappa_linear" (each null where it is 0/0, as
// scikit-learn's NaN), "per_class": [{"precision", "recall", "f1", "support"}],
// "difference_counts" (predicted - true from -(K-1)), "warnings" (one line per null metric), and
// with probabilities "calibration": {"bins": [{"lo", "hi", "count", "mean_expected",
// "mean_true_value"}], "error"}}.
#pragma once

#include <nlohmann/json.hpp>

#include "graspscope/export/export.hpp"
#include "graspscope/sessions/confusion_metrics.hpp"

namespace graspscope::exporting {

GRASPSCOPE_EXPORT_INTERNAL nlohmann::json confusion_json(const sessions::ConfusionMetrics& metrics);

}  // namespace graspscope::exporting
