// metrics.json as confusion_json writes it, read back by Python's json and compared key by key
// with scikit-learn's metrics of the same samples (tests/sessions/confusion_reference.py): with
// probabilities (the calibration table) and with class ids only, a class never predicted;
// constant raters, whose kappas are null where they agree.
#include "confusion_json.hpp"

#include <gtest/gtest.h>

#include "graspscope/core/json_file.hpp"
#include "graspscope/export/class_predictions_file.hpp"
#include "test_support.hpp"

namespace graspscope::exporting {
namespace {

namespace fs = std::filesystem;
using testing::quoted;

// Runs confusion_reference.py's function `call` with dir and the arguments; returns its stdout.
std::string run_reference(const fs::path& dir, const std::string& call) {
  const auto r = testing::run_python(R"(
import sys, json
sys.path.insert(0, sys.argv[1] + "/tests/sessions")
import confusion_reference as c
d = sys.argv[2]
)" + call,
                                     quoted(testing::source_dir()) + " " + quoted(dir));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out;
}

// The samples' metrics.json against the reference: "ok", else the differences.
std::string check_metrics_json(const fs::path& dir, int classes, bool probabilities) {
  return run_reference(dir,
                       "m = json.load(open(d + '/metrics.json'))\n"
                       "bad = c.mismatches(m, c.reference(d, " +
                           std::to_string(classes) + ", " + (probabilities ? "True" : "False") +
                           "))\n"
                           "print('\\n'.join(bad) if bad else 'ok')\n");
}

TEST(ConfusionJson, WithProbabilitiesReadsBackAsScikitLearnsMetrics) {
  testing::ScratchDir dir;
  run_reference(dir.path(), "c.make_samples(d, 6, 1500, 11, never_true=5)\n");
  const sessions::ClassPredictions p =
      read_class_predictions(dir / "truth.npy", dir / "probs.npy", std::nullopt);
  ASSERT_TRUE(p.probabilities.has_value());
  write_json_file(dir / "metrics.json", confusion_json(sessions::confusion_metrics(p)));
  EXPECT_EQ(check_metrics_json(dir.path(), 6, true), "ok\n");
}

TEST(ConfusionJson, ClassIdsOnlyHaveNoCalibration) {
  testing::ScratchDir dir;
  run_reference(dir.path(), "c.make_samples(d, 4, 300, 3, never_predicted=2)\n");
  const sessions::ClassPredictions p =
      read_class_predictions(dir / "truth.npy", dir / "pred.npy", 4);
  write_json_file(dir / "metrics.json", confusion_json(sessions::confusion_metrics(p)));
  EXPECT_EQ(check_metrics_json(dir.path(), 4, false), "ok\n");
}

// Two raters constant at class 1: scikit-learn's kappas are NaN, metrics.json's null, and its
// warnings name them.
TEST(ConfusionJson, ConstantRatersThatAgreeHaveNullKappasAndAWarning) {
  testing::ScratchDir dir;
  run_reference(dir.path(), "c.make_samples(d, 4, 100, 5, only_true=1, only_predicted=1)\n");
  const sessions::ClassPredictions p =
      read_class_predictions(dir / "truth.npy", dir / "pred.npy", 4);
  const nlohmann::json j = confusion_json(sessions::confusion_metrics(p));
  EXPECT_TRUE(j["qwk"].is_null());
  EXPECT_TRUE(j["kappa_linear"].is_null());
  write_json_file(dir / "metrics.json", j);
  EXPECT_EQ(check_metrics_json(dir.path(), 4, false), "ok\n");
}

// Only the truth constant: the kappas are 0, defined, and there is no warning.
TEST(ConfusionJson, OneConstantRaterHasKappasOfZero) {
  testing::ScratchDir dir;
  run_reference(dir.path(), "c.make_samples(d, 4, 100, 5, only_true=2)\n");
  const sessions::ClassPredictions p =
      read_class_predictions(dir / "truth.npy", dir / "probs.npy", std::nullopt);
  const nlohmann::json j = confusion_json(sessions::confusion_metrics(p));
  EXPECT_TRUE(j["qwk"].is_number());
  EXPECT_TRUE(j["warnings"].empty());
  write_json_file(dir / "metrics.json", j);
  EXPECT_EQ(check_metrics_json(dir.path(), 4, true), "ok\n");
}

}  // namespace
}  // namespace graspscope::exporting
