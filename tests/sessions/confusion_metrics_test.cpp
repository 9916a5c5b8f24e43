// Confusion metrics against scikit-learn (Debian's python3-sklearn, through
// confusion_reference.py) on the same samples: the matrix and its normalisations, accuracy,
// per-class precision/recall/F1/support, both weighted kappas, MAE, off-by-one, the spread and
// the calibration table; classes never true or never predicted; constant raters (kappa NaN where
// both agree); no samples; a perfect model's analytic truths.
#include "graspscope/sessions/confusion_metrics.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "graspscope/core/npy.hpp"
#include "test_support.hpp"

namespace graspscope::sessions {
namespace {

namespace fs = std::filesystem;
using testing::quoted;

constexpr double kTolerance = 1e-12;

std::vector<int> read_ids(const fs::path& path) {
  std::vector<int> ids;
  for (double v : npy_as_doubles(read_npy(path))) ids.push_back(static_cast<int>(v));
  return ids;
}

// confusion_reference.py makes the samples in dir, and returns scikit-learn's metrics of them.
nlohmann::json make_samples_and_reference(const fs::path& dir, const std::string& make_arguments,
                                          int classes, bool probabilities) {
  const auto r = testing::run_python(
      R"(
import sys, json
sys.path.insert(0, sys.argv[1] + "/tests/sessions")
import confusion_reference as c
d, classes = sys.argv[2], int(sys.argv[3])
c.make_samples(d, classes, )" +
          make_arguments + R"()
print(json.dumps(c.reference(d, classes, sys.argv[4] == "1")))
)",
      quoted(testing::source_dir()) + " " + quoted(dir) + " " + std::to_string(classes) +
          (probabilities ? " 1" : " 0"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

ClassPredictions read_samples(const fs::path& dir, int classes, bool probabilities) {
  ClassPredictions p;
  p.classes = classes;
  p.truth = read_ids(dir / "truth.npy");
  p.predicted = read_ids(dir / "pred.npy");
  if (probabilities) {
    const std::vector<double> v = npy_as_doubles(read_npy(dir / "probs.npy"));
    p.probabilities.emplace();
    for (std::size_t s = 0; s < p.truth.size(); ++s)
      p.probabilities->emplace_back(v.begin() + s * classes, v.begin() + (s + 1) * classes);
  }
  return p;
}

void expect_near(const std::vector<std::vector<double>>& found, const nlohmann::json& expected,
                 const std::string& what) {
  ASSERT_EQ(found.size(), expected.size()) << what;
  for (std::size_t i = 0; i < found.size(); ++i) {
    ASSERT_EQ(found[i].size(), expected[i].size()) << what;
    for (std::size_t j = 0; j < found[i].size(); ++j)
      EXPECT_NEAR(found[i][j], expected[i][j].get<double>(), kTolerance) << what << i << j;
  }
}

// A metric scikit-learn gives as NaN is null in the reference, and must be undefined here.
void expect_metric(const std::optional<double>& found, const nlohmann::json& expected,
                   const std::string& what) {
  if (expected.is_null()) {
    EXPECT_FALSE(found.has_value()) << what << " = " << found.value_or(0.0);
    return;
  }
  ASSERT_TRUE(found.has_value()) << what;
  EXPECT_NEAR(*found, expected.get<double>(), kTolerance) << what;
}

void expect_equals_reference(const ConfusionMetrics& m, const nlohmann::json& r) {
  ASSERT_FALSE(r.is_null());
  EXPECT_EQ(m.samples, r["samples"].get<std::size_t>());
  EXPECT_EQ(m.classes, r["classes"].get<int>());
  EXPECT_EQ(nlohmann::json(m.counts), r["matrix"]);
  expect_near(m.row_normalised, r["row_normalised"], "row_normalised");
  expect_near(m.column_normalised, r["column_normalised"], "column_normalised");
  expect_metric(m.accuracy, r["accuracy"], "accuracy");
  expect_metric(m.mae, r["mae"], "mae");
  expect_metric(m.off_by_one, r["off_by_one"], "off_by_one");
  expect_metric(m.qwk, r["qwk"], "qwk");
  expect_metric(m.kappa_linear, r["kappa_linear"], "kappa_linear");
  // A warning names each undefined metric; none where all are defined.
  EXPECT_EQ(m.warnings.empty(), r["warnings"].empty()) << nlohmann::json(m.warnings);
  for (const auto& key : r["warnings"]) {
    bool named = false;
    for (const std::string& w : m.warnings)
      named = named || w.find(key.get<std::string>()) != w.npos;
    EXPECT_TRUE(named) << key << " in " << nlohmann::json(m.warnings);
  }
  ASSERT_EQ(m.per_class.size(), r["per_class"].size());
  for (std::size_t c = 0; c < m.per_class.size(); ++c) {
    const nlohmann::json& s = r["per_class"][c];
    EXPECT_NEAR(m.per_class[c].precision, s["precision"].get<double>(), kTolerance) << c;
    EXPECT_NEAR(m.per_class[c].recall, s["recall"].get<double>(), kTolerance) << c;
    EXPECT_NEAR(m.per_class[c].f1, s["f1"].get<double>(), kTolerance) << c;
    EXPECT_EQ(m.per_class[c].support, s["support"].get<std::size_t>()) << c;
  }
  EXPECT_EQ(m.difference_counts, r["difference_counts"].get<std::vector<double>>());
  if (!r.contains("calibration")) {
    EXPECT_TRUE(m.calibration.empty());
    return;
  }
  const nlohmann::json& bins = r["calibration"]["bins"];
  ASSERT_EQ(m.calibration.size(), bins.size());
  for (std::size_t b = 0; b < bins.size(); ++b) {
    EXPECT_EQ(m.calibration[b].lo, bins[b]["lo"].get<double>());
    EXPECT_EQ(m.calibration[b].hi, bins[b]["hi"].get<double>());
    EXPECT_EQ(m.calibration[b].count, bins[b]["count"].get<std::size_t>()) << b;
    EXPECT_NEAR(m.calibration[b].mean_expected, bins[b]["mean_expected"].get<double>(), 1e-9);
    EXPECT_NEAR(m.calibration[b].mean_true_value, bins[b]["mean_true_value"].get<double>(),
                kTolerance);
  }
  EXPECT_NEAR(m.calibration_error, r["calibration"]["error"].get<double>(), 1e-9);
}

TEST(ConfusionMetrics, SixBinsWithProbabilitiesEqualScikitLearn) {
  testing::ScratchDir dir;
  const auto reference = make_samples_and_reference(dir.path(), "1500, 11, never_true=5", 6, true);
  expect_equals_reference(confusion_metrics(read_samples(dir.path(), 6, true)), reference);
}

// Empty rows and columns: precision, recall and the normalisations are 0 there (zero_division=0).
TEST(ConfusionMetrics, ClassesNeverTrueOrNeverPredictedEqualScikitLearn) {
  testing::ScratchDir dir;
  const auto reference =
      make_samples_and_reference(dir.path(), "300, 3, never_true=3, never_predicted=2", 4, false);
  const ConfusionMetrics m = confusion_metrics(read_samples(dir.path(), 4, false));
  expect_equals_reference(m, reference);
  EXPECT_EQ(m.per_class[2].precision, 0.0);
  EXPECT_EQ(m.per_class[3].recall, 0.0);
}

// Both raters give every sample class 2: the kappas are 0/0, NaN in scikit-learn (which warns),
// undefined here with a warning. Accuracy, MAE and the rest stay defined.
TEST(ConfusionMetrics, ConstantRatersThatAgreeHaveUndefinedKappasAsScikitLearn) {
  testing::ScratchDir dir;
  const auto reference =
      make_samples_and_reference(dir.path(), "200, 5, only_true=2, only_predicted=2", 6, true);
  ASSERT_TRUE(reference["qwk"].is_null());
  ASSERT_TRUE(reference["kappa_linear"].is_null());
  const ConfusionMetrics m = confusion_metrics(read_samples(dir.path(), 6, true));
  expect_equals_reference(m, reference);
  EXPECT_EQ(m.accuracy, 1.0);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("undefined"), std::string::npos) << m.warnings[0];
}

// One constant rater: the observed disagreement equals the expected one, so both kappas are 0,
// defined, as in scikit-learn; no warning.
TEST(ConfusionMetrics, OneConstantRaterHasKappasOfZeroAsScikitLearn) {
  for (const std::string constant : {"only_true=3", "only_predicted=1"}) {
    testing::ScratchDir dir;
    const auto reference = make_samples_and_reference(dir.path(), "200, 7, " + constant, 6, false);
    const ConfusionMetrics m = confusion_metrics(read_samples(dir.path(), 6, false));
    expect_equals_reference(m, reference);
    ASSERT_TRUE(m.qwk.has_value()) << constant;
    EXPECT_NEAR(*m.qwk, 0.0, kTolerance) << constant;
    EXPECT_TRUE(m.warnings.empty()) << constant;
  }
}

// No samples: every mean is 0/0 (numpy's mean and scikit-learn's accuracy_score give NaN).
TEST(ConfusionMetrics, NoSamplesLeaveTheMeansAndKappasUndefined) {
  ClassPredictions p;
  p.classes = 3;
  const ConfusionMetrics m = confusion_metrics(p);
  EXPECT_FALSE(m.accuracy || m.mae || m.off_by_one || m.qwk || m.kappa_linear);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("no samples"), std::string::npos) << m.warnings[0];
}

TEST(ConfusionMetrics, PerfectModelAgreesCompletely) {
  ClassPredictions p;
  p.classes = 3;
  p.truth = {0, 1, 2, 2, 1, 0, 2};
  p.predicted = p.truth;
  p.probabilities.emplace();
  for (int t : p.truth) {
    std::vector<double> row(3, 0.0);
    row[t] = 1.0;
    p.probabilities->push_back(row);
  }
  const ConfusionMetrics m = confusion_metrics(p);
  EXPECT_EQ(m.accuracy, 1.0);
  EXPECT_EQ(m.mae, 0.0);
  EXPECT_EQ(m.off_by_one, 1.0);
  EXPECT_DOUBLE_EQ(m.qwk.value_or(0.0), 1.0);
  EXPECT_DOUBLE_EQ(m.kappa_linear.value_or(0.0), 1.0);
  EXPECT_EQ(m.difference_counts, (std::vector<double>{0, 0, 7, 0, 0}));
  for (const ClassScores& s : m.per_class) EXPECT_EQ(s.f1, 1.0);
  EXPECT_EQ(m.calibration_error, 0.0);  // E is the true class's value z
}

}  // namespace
}  // namespace graspscope::sessions
