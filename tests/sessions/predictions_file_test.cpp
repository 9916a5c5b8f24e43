// Predictions files: .npy and .csv matched by grasp id, logits and probabilities, and every bad
// file named with its problem.
#include "predictions_file.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "graspscope/core/error.hpp"
#include "graspscope/core/npy.hpp"
#include "test_support.hpp"

namespace graspscope::sessions {
namespace {

TEST(PredictionsFile, NpyRowsAreGraspIds) {
  testing::ScratchDir dir;
  const std::vector<float> rows{0, 0, 1, 1, 0, 0};  // 2 x 3 probabilities
  write_npy(dir / "p.npy", make_npy(NpyType::kFloat32, {2, 3}, rows.data()));
  const auto q = read_predictions(dir / "p.npy", {1, 0}, ModelOutputs::kProbabilities);
  ASSERT_EQ(q.size(), 2u);
  EXPECT_DOUBLE_EQ(q[0].expected, 0.0);  // grasp 1: class 0
  EXPECT_DOUBLE_EQ(q[1].expected, 1.0);  // grasp 0: class 2 of 3
  const std::vector<double> binary{0.25, 0.9};
  write_npy(dir / "b.npy", make_npy(NpyType::kFloat64, {2}, binary.data()));
  const auto b = read_predictions(dir / "b.npy", {0, 1}, ModelOutputs::kLogits);
  EXPECT_DOUBLE_EQ(b[0].expected, 0.25);  // an N-vector is p(positive) whatever --outputs says
  EXPECT_EQ(b[1].p.size(), 2u);
  testing::expect_file_error([&] { read_predictions(dir / "p.npy", {2}, ModelOutputs::kLogits); },
                             dir / "p.npy", "no prediction for grasp id 2");
}

TEST(PredictionsFile, CsvMatchesIdsAndAppliesSoftmax) {
  testing::ScratchDir dir;
  testing::write_text(dir / "p.csv", "id,l0,l1\n7, 0.0, 1.5\n3,2.0,-1\n");
  const auto q = read_predictions(dir / "p.csv", {3, 7}, ModelOutputs::kLogits);
  EXPECT_NEAR(q[0].expected, 1.0 / (1.0 + std::exp(3.0)), 1e-15);
  EXPECT_NEAR(q[1].expected, 1.0 / (1.0 + std::exp(-1.5)), 1e-15);
}

TEST(PredictionsFile, BadFilesAreNamedErrors) {
  testing::ScratchDir dir;
  const auto check = [&](const std::string& text, const std::string& reason) {
    testing::write_text(dir / "p.csv", text);
    testing::expect_file_error([&] { read_predictions(dir / "p.csv", {0}, ModelOutputs::kLogits); },
                               dir / "p.csv", reason);
  };
  check("l0,l1\n0,1\n", "'id' column");
  check("id,l0,l1\n0,1\n", "line 2: 2 cells");
  check("id,l0,l1\n0,1,x\n", "line 2: 'x' is not a finite number");
  check("id,l0,l1\n0,1,2\n0,1,2\n", "grasp id 0 repeats");
  check("id,l0,l1\n1,1,2\n", "no prediction for grasp id 0");
  testing::write_text(dir / "p.txt", "id,l0\n");
  testing::expect_file_error([&] { read_predictions(dir / "p.txt", {0}, ModelOutputs::kLogits); },
                             dir / "p.txt", ".npy or .csv");
}

}  // namespace
}  // namespace graspscope::sessions
