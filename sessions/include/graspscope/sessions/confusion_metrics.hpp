// Confusion matrices and ordinal metrics for binned grasp-quality models (thesis 4.6, Figure
// 4.11): for ordered quality bins, predicting bin 2 as 6 is much worse than as 3. Every number
// follows scikit-learn's definitions (confusion_matrix with normalize, precision_recall_fscore_
// support with zero_division=0, cohen_kappa_score over all K classes) and the tests compare them.
// A metric that is 0/0 is nullopt where scikit-learn gives NaN (the kappas of two raters that are
// constant and agree, every mean of no samples), with a warning; where scikit-learn defines 0/0
// as 0 (precision, recall, F1 with zero_division=0, the normalised matrices) it is 0 here too.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

struct ClassPredictions {
  int classes = 6;
  std::vector<int> truth;      // class ids 0 .. K-1
  std::vector<int> predicted;  // class ids 0 .. K-1 (the argmax where probabilities are given)
  // Per sample, K class probabilities (from the model's probabilities or soft-maxed logits).
  std::optional<std::vector<std::vector<double>>> probabilities;
};

struct ClassScores {
  double precision = 0.0, recall = 0.0, f1 = 0.0;
  std::size_t support = 0;  // true samples of the class
};

// One row of the reliability table: samples whose expected quality E fell in [lo, hi).
struct CalibrationBin {
  double lo = 0.0, hi = 0.0;
  std::size_t count = 0;
  double mean_expected = 0.0;    // mean E
  double mean_true_value = 0.0;  // mean z of the true classes
};

struct ConfusionMetrics {
  int classes = 0;
  std::size_t samples = 0;
  std::vector<std::vector<std::size_t>> counts;                        // [true][predicted]
  std::vector<std::vector<double>> row_normalised, column_normalised;  // 0 where a sum is 0
  // nullopt where undefined (see above), each such metric named in warnings.
  std::optional<double> accuracy;
  std::optional<double> mae;         // mean |true - predicted| in bins
  std::optional<double> off_by_one;  // share with |true - predicted| <= 1
  std::optional<double> qwk;         // quadratic-weighted Cohen's kappa
  std::optional<double> kappa_linear;
  std::vector<ClassScores> per_class;
  std::vector<double> difference_counts;    // samples by predicted - true, from -(K-1) to K-1
  std::vector<CalibrationBin> calibration;  // with probabilities: 10 bins of E over [0, 1]
  double calibration_error = 0.0;           // count-weighted mean |mean E - mean z|
  std::vector<std::string> warnings;        // one line per undefined metric
};

GRASPSCOPE_SESSIONS_API ConfusionMetrics confusion_metrics(const ClassPredictions& predictions);

}  // namespace graspscope::sessions
