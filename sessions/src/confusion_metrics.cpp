#include "graspscope/sessions/confusion_metrics.hpp"

#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

#include "graspscope/core/error.hpp"
#include "graspscope/sessions/grasp_quality.hpp"

namespace graspscope::sessions {
namespace {

constexpr int kCalibrationBins = 10;

// Cohen's kappa with weights w(i, j) over all K classes: 1 - sum w O / sum w E, E the outer
// product of the marginals over N. With w 0 on the diagonal, sum w E is 0 only where both raters
// give one and the same class to every sample: then kappa is 0/0 (scikit-learn: NaN), nullopt.
template <typename Weight>
std::optional<double> weighted_kappa(const std::vector<std::vector<std::size_t>>& counts, double n,
                                     Weight weight) {
  const std::size_t k = counts.size();
  std::vector<double> rows(k, 0.0), cols(k, 0.0);
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j) {
      rows[i] += counts[i][j];
      cols[j] += counts[i][j];
    }
  double observed = 0.0, expected = 0.0;
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j) {
      const double w = weight(static_cast<double>(i), static_cast<double>(j));
      observed += w * counts[i][j];
      expected += w * rows[i] * cols[j] / n;
    }
  if (expected > 0) return 1.0 - observed / expected;
  return std::nullopt;
}

// 0 where b is 0, as scikit-learn's zero_division=0 and confusion_matrix's normalize give.
double ratio(double a, double b) { return b > 0 ? a / b : 0.0; }

}  // namespace

ConfusionMetrics confusion_metrics(const ClassPredictions& p) {
  GS_CHECK(p.classes >= 2, "at least two classes");
  GS_CHECK(p.truth.size() == p.predicted.size(), "one prediction per sample");
  const std::size_t k = static_cast<std::size_t>(p.classes);
  ConfusionMetrics m;
  m.classes = p.classes;
  m.samples = p.truth.size();
  m.counts.assign(k, std::vector<std::size_t>(k, 0));
  m.difference_counts.assign(2 * k - 1, 0.0);
  double abs_error = 0.0, near = 0.0, correct = 0.0;
  for (std::size_t s = 0; s < m.samples; ++s) {
    const int t = p.truth[s], q = p.predicted[s];
    GS_CHECK(t >= 0 && t < p.classes && q >= 0 && q < p.classes, "class ids in range");
    ++m.counts[t][q];
    abs_error += std::abs(t - q);
    near += std::abs(t - q) <= 1;
    correct += t == q;
    m.difference_counts[q - t + p.classes - 1] += 1.0;
  }
  const double n = static_cast<double>(m.samples);
  if (n > 0) {
    m.accuracy = correct / n;
    m.mae = abs_error / n;
    m.off_by_one = near / n;
  } else {
    m.warnings.push_back(
        "no samples: accuracy, mae, off_by_one, qwk and kappa_linear are undefined (0/0)");
  }
  m.row_normalised.assign(k, std::vector<double>(k, 0.0));
  m.column_normalised.assign(k, std::vector<double>(k, 0.0));
  std::vector<double> rows(k, 0.0), cols(k, 0.0);
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j) {
      rows[i] += m.counts[i][j];
      cols[j] += m.counts[i][j];
    }
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j) {
      m.row_normalised[i][j] = ratio(m.counts[i][j], rows[i]);
      m.column_normalised[i][j] = ratio(m.counts[i][j], cols[j]);
    }
  for (std::size_t c = 0; c < k; ++c) {
    ClassScores s;
    s.support = static_cast<std::size_t>(rows[c]);
    s.precision = ratio(m.counts[c][c], cols[c]);
    s.recall = ratio(m.counts[c][c], rows[c]);
    s.f1 = ratio(2 * s.precision * s.recall, s.precision + s.recall);
    m.per_class.push_back(s);
  }
  if (n > 0) {
    m.qwk = weighted_kappa(m.counts, n, [](double i, double j) { return (i - j) * (i - j); });
    m.kappa_linear =
        weighted_kappa(m.counts, n, [](double i, double j) { return std::abs(i - j); });
    if (!m.qwk || !m.kappa_linear)
      m.warnings.push_back("truth and predictions are class " + std::to_string(p.truth.front()) +
                           " for every sample: qwk and kappa_linear are undefined (0/0)");
  }
  if (p.probabilities) {
    GS_CHECK(p.probabilities->size() == m.samples, "one probability row per sample");
    const std::vector<double> z = class_values(p.classes);
    m.calibration.resize(kCalibrationBins);
    for (int b = 0; b < kCalibrationBins; ++b) {
      m.calibration[b].lo = static_cast<double>(b) / kCalibrationBins;
      m.calibration[b].hi = static_cast<double>(b + 1) / kCalibrationBins;
    }
    for (std::size_t s = 0; s < m.samples; ++s) {
      double e = 0.0;
      for (std::size_t c = 0; c < k; ++c) e += (*p.probabilities)[s][c] * z[c];
      const int b = std::min(static_cast<int>(e * kCalibrationBins), kCalibrationBins - 1);
      CalibrationBin& bin = m.calibration[std::max(b, 0)];
      ++bin.count;
      bin.mean_expected += e;
      bin.mean_true_value += z[p.truth[s]];
    }
    for (CalibrationBin& bin : m.calibration) {
      if (bin.count == 0) continue;
      bin.mean_expected /= static_cast<double>(bin.count);
      bin.mean_true_value /= static_cast<double>(bin.count);
      m.calibration_error += bin.count * std::abs(bin.mean_expected - bin.mean_true_value) / n;
    }
  }
  return m;
}

}  // namespace graspscope::sessions
