#include "graspscope/export/class_predictions_file.hpp"

#include <cmath>

#include "graspscope/core/error.hpp"
#include "graspscope/core/numeric_file.hpp"
#include "graspscope/sessions/grasp_quality.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;
namespace {

constexpr int kMaxClasses = 1000;

std::vector<int> class_ids(const std::vector<double>& values, int classes, const fs::path& path) {
  std::vector<int> ids;
  ids.reserve(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (!std::isfinite(v) || v != std::floor(v) || v < 0 || v >= classes) {
      char text[32];
      std::snprintf(text, sizeof text, "%g", v);
      throw_file_error(path, "value " + std::to_string(i) + " (" + text +
                                 ") is not a class id in 0.." + std::to_string(classes - 1));
    }
    ids.push_back(static_cast<int>(v));
  }
  return ids;
}

}  // namespace

sessions::ClassPredictions read_class_predictions(const fs::path& truth,
                                                  const fs::path& predictions,
                                                  std::optional<int> classes) {
  const std::vector<double> t = read_numeric_values(truth);
  if (t.empty()) throw_file_error(truth, "holds no samples (expected one class id per sample)");
  const NumericTable p = read_numeric_table(predictions);
  const bool per_class = p.columns >= 2;
  sessions::ClassPredictions out;
  out.classes = classes     ? *classes
                : per_class ? static_cast<int>(p.columns)
                            : sessions::kQualityClasses;
  if (out.classes < 2) throw Error("--classes must be at least 2");
  // The matrices are K x K.
  if (out.classes > kMaxClasses && classes)
    throw Error("--classes must be at most " + std::to_string(kMaxClasses));
  if (out.classes > kMaxClasses)
    throw_file_error(predictions, "has " + std::to_string(out.classes) + " columns, more than " +
                                      std::to_string(kMaxClasses) + " classes");
  if (p.rows != t.size())
    throw_file_error(predictions, "has " + std::to_string(p.rows) + " samples, " + truth.string() +
                                      " has " + std::to_string(t.size()));
  out.truth = class_ids(t, out.classes, truth);
  if (!per_class) {
    out.predicted = class_ids(p.values, out.classes, predictions);
    return out;
  }
  if (static_cast<int>(p.columns) != out.classes)
    throw_file_error(predictions, "rows have " + std::to_string(p.columns) +
                                      " values, one per "
                                      "class of " +
                                      std::to_string(out.classes));
  // Probabilities when every row is non-negative and sums to 1, else logits.
  bool probabilities = true;
  for (std::size_t r = 0; r < p.rows && probabilities; ++r) {
    double sum = 0.0;
    for (std::size_t c = 0; c < p.columns; ++c) {
      sum += p.at(r, c);
      probabilities = probabilities && p.at(r, c) >= 0;
    }
    probabilities = probabilities && std::abs(sum - 1.0) < 1e-3;
  }
  const auto kind =
      probabilities ? sessions::ModelOutputs::kProbabilities : sessions::ModelOutputs::kLogits;
  out.probabilities.emplace();
  for (std::size_t r = 0; r < p.rows; ++r) {
    const std::vector<double> row(p.values.begin() + r * p.columns,
                                  p.values.begin() + (r + 1) * p.columns);
    const sessions::Quality q = sessions::quality_from_outputs(
        row, kind, predictions.string() + ": sample " + std::to_string(r));
    out.predicted.push_back(q.most_likely);
    out.probabilities->push_back(q.p);
  }
  return out;
}

}  // namespace graspscope::exporting
