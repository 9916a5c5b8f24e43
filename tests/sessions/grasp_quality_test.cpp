// Quality classes, soft-max, expected quality (thesis eqs. 5.1, 5.2) and metric bins, checked
// against closed forms.
#include "graspscope/sessions/grasp_quality.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {
namespace {

TEST(GraspQuality, ClassValuesAreEvenlySpaced) {
  const std::vector<double> six{0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
  const std::vector<double> z = class_values(6);
  ASSERT_EQ(z.size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(z[k], six[k], 1e-15);
  EXPECT_EQ(class_values(2), (std::vector<double>{0.0, 1.0}));
}

TEST(GraspQuality, SoftmaxIsStableAndExact) {
  const std::vector<double> logits{1.0, 2.0, 3.0};
  const double sum = std::exp(1.0) + std::exp(2.0) + std::exp(3.0);
  const auto p = softmax(logits);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], std::exp(logits[k]) / sum, 1e-15);
  const auto big = softmax(std::vector<double>{1000.0, 1000.0});  // no overflow
  EXPECT_DOUBLE_EQ(big[0], 0.5);
}

TEST(GraspQuality, ExpectedQualityIsTheMeanClassValue) {
  const Quality q = quality_from_distribution({1, 0, 0, 1, 0, 2}, "test");  // normalised
  EXPECT_NEAR(q.p[5], 0.5, 1e-15);
  EXPECT_NEAR(q.expected, 0.25 * 0.6 + 0.5 * 1.0, 1e-15);
  EXPECT_EQ(q.most_likely, 5);
  const Quality tie = quality_from_distribution({0.5, 0.5}, "test");
  EXPECT_EQ(tie.most_likely, 0);  // the lower class on ties
  EXPECT_DOUBLE_EQ(tie.expected, 0.5);
  EXPECT_THROW(quality_from_distribution({0.5}, "test"), Error);
  EXPECT_THROW(quality_from_distribution({0.5, -0.1}, "test"), Error);
  EXPECT_THROW(quality_from_distribution({0.0, 0.0}, "test"), Error);
}

TEST(GraspQuality, OutputsAreLogitsOrProbabilities) {
  const std::vector<double> v{0.0, std::log(3.0)};
  EXPECT_NEAR(quality_from_outputs(v, ModelOutputs::kLogits, "t").expected, 0.75, 1e-15);
  const std::vector<double> p{0.2, 0.6};
  EXPECT_NEAR(quality_from_outputs(p, ModelOutputs::kProbabilities, "t").expected, 0.75, 1e-15);
  EXPECT_THROW(quality_from_outputs(std::vector<double>{NAN, 1.0}, ModelOutputs::kLogits, "t"),
               Error);
  EXPECT_EQ(parse_model_outputs("probabilities", "t"), ModelOutputs::kProbabilities);
  EXPECT_THROW(parse_model_outputs("scores", "t"), Error);
}

TEST(GraspQuality, MetricBinsPutZeroAndCollisionsInClassZero) {
  const MetricBins bins = default_epsilon_bins();
  EXPECT_EQ(bins.classes(), 6);
  EXPECT_EQ(bins.class_of(0.0, false), 0);
  EXPECT_EQ(bins.class_of(0.01, true), 0);
  EXPECT_EQ(bins.class_of(0.0001, false), 1);
  EXPECT_EQ(bins.class_of(0.001, false), 3);  // an edge belongs to the class above it
  EXPECT_EQ(bins.class_of(0.0012, false), 3);
  EXPECT_EQ(bins.class_of(0.002, false), 5);  // Dex-Net's positive
  EXPECT_EQ(bins.class_of(0.02, false), 5);
  EXPECT_NO_THROW(bins.validate("test"));
  EXPECT_THROW((MetricBins{{0.002, 0.001}}.validate("test")), Error);
  EXPECT_THROW((MetricBins{{}}.validate("test")), Error);
  EXPECT_THROW((MetricBins{{0.0, 0.001}}.validate("test")), Error);
}

}  // namespace
}  // namespace graspscope::sessions
