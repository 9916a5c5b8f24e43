// Binning grasp metrics into quality classes: equal percentile counts, geometric log edges,
// exact Jenks (never worse than scikit-learn's KMeans with 20 restarts, computed by Debian's
// python3-sklearn), normalised Jenks as Jenks of the clipped z-scores, the strict threshold,
// collision flags, non-finite values, and edge stability.
#include "graspscope/sessions/quality_bins.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "graspscope/core/error.hpp"
#include "graspscope/core/npy.hpp"
#include "jenks.hpp"
#include "test_support.hpp"

namespace graspscope::sessions {
namespace {

// Epsilon-like: a skewed positive metric with a share of exact zeros (collisions).
std::vector<double> skewed_metric(std::size_t n, unsigned seed, double zero_share = 0.3) {
  std::mt19937_64 random(seed);
  std::gamma_distribution<double> gamma(1.5, 0.001);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x(n);
  for (double& v : x) v = u(random) < zero_share ? 0.0 : gamma(random);
  return x;
}

Binning bin(const std::vector<double>& x, BinMethod method, int classes = 6) {
  BinOptions o;
  o.method = method;
  o.classes = classes;
  return bin_metric({x, {}}, o, "test");
}

TEST(QualityBins, PercentileClassesHoldEqualCounts) {
  std::vector<double> x(200, 0.0);
  for (int i = 1; i <= 1000; ++i) x.push_back(i * 1e-5);
  const Binning b = bin(x, BinMethod::kPercentile);
  EXPECT_EQ(b.counts, (std::vector<std::size_t>{200, 200, 200, 200, 200, 200}));
  EXPECT_EQ(b.class_values, class_values(6));
  EXPECT_EQ(label_values(b, {x, {}})[0], 0);  // no flags: a zero metric is a collision
  EXPECT_EQ(b.label_of(1e-2, false), 5);
}

TEST(QualityBins, LogEdgesAreGeometric) {
  const std::vector<double> x = skewed_metric(5000, 2);
  const Binning b = bin(x, BinMethod::kLog);
  ASSERT_EQ(b.edges.size(), 4u);
  for (std::size_t k = 1; k < b.edges.size(); ++k)
    EXPECT_NEAR(b.edges[k] / b.edges[k - 1], b.edges[1] / b.edges[0], 1e-9);
  double lo = INFINITY, hi = 0;
  for (double v : x)
    if (v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
  EXPECT_NEAR(std::log(b.edges[0]), std::log(lo) + (std::log(hi) - std::log(lo)) / 5, 1e-9);
}

TEST(QualityBins, JenksLabelsArePartitionsAndNeverWorseThanKMeans) {
  const std::vector<double> x = skewed_metric(4000, 3);
  const Binning b = bin(x, BinMethod::kJenks);
  ASSERT_EQ(b.edges.size(), 4u);
  double within = 0.0;
  for (int c = 1; c < 6; ++c) within += b.within_ss[c];
  // The same optimum as the partition itself.
  std::vector<double> positive;
  for (double v : x)
    if (v != 0) positive.push_back(v);
  std::sort(positive.begin(), positive.end());
  EXPECT_NEAR(within, exact_jenks(collapse_sorted(positive), 5).within_ss, 1e-12);
  // scikit-learn's KMeans (the thesis code's method) on the same values: ours is optimal.
  testing::ScratchDir dir;
  write_npy(dir / "x.npy", make_npy(NpyType::kFloat64, {positive.size()}, positive.data()));
  const auto r = testing::run_python(R"(
import sys, numpy as np
from sklearn.cluster import KMeans
x = np.load(sys.argv[1]).reshape(-1, 1)
km = KMeans(n_clusters=5, n_init=20, random_state=0).fit(x)
print(repr(km.inertia_))
)",
                                     testing::shell_quote((dir / "x.npy").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double kmeans = std::stod(r.out);
  EXPECT_LE(within, kmeans * (1 + 1e-12));
  EXPECT_GT(within, 0.5 * kmeans);  // the same problem, so not wildly different
  // GVF = 1 - SDCM / SDAM over the non-collision values.
  double mean = 0, sdam = 0;
  for (double v : positive) mean += v;
  mean /= positive.size();
  for (double v : positive) sdam += (v - mean) * (v - mean);
  EXPECT_NEAR(b.gvf, 1 - within / sdam, 1e-12);
  EXPECT_GT(b.gvf, 0.9);
}

TEST(QualityBins, NormalisedJenksIsJenksOfClippedZScores) {
  // Without values beyond 3 sigma, z-scoring changes nothing: the same edges as Jenks.
  std::vector<double> calm;
  for (int i = 1; i <= 600; ++i) calm.push_back(1e-3 * (1 + std::sin(i * 0.37)) + 1e-4);
  EXPECT_EQ(bin(calm, BinMethod::kJenksNormalised).edges, bin(calm, BinMethod::kJenks).edges);
  // With outliers the clip groups them: the edges are Jenks's on the clipped values.
  std::vector<double> wild = calm;
  for (double v : {0.05, 0.08, 0.2}) wild.push_back(v);
  const Binning normalised = bin(wild, BinMethod::kJenksNormalised);
  double mean = 0, var = 0;
  for (double v : wild) mean += v;
  mean /= wild.size();
  for (double v : wild) var += (v - mean) * (v - mean);
  const double hi = mean + 3 * std::sqrt(var / wild.size());
  std::vector<double> clipped;
  for (double v : wild) clipped.push_back(std::min(v, hi));
  const Binning plain_clipped = bin(clipped, BinMethod::kJenks);
  EXPECT_EQ(label_values(normalised, {wild, {}}), label_values(plain_clipped, {clipped, {}}));
  EXPECT_NE(normalised.edges, bin(wild, BinMethod::kJenks).edges);  // the outliers matter
}

TEST(QualityBins, ThresholdIsStrictAndFlagsOverrideZero) {
  const std::vector<double> x{0.0, 0.001, 0.002, 0.0021, 0.01};
  const Binning t = bin(x, BinMethod::kThreshold);
  EXPECT_EQ(t.classes, 2);
  EXPECT_EQ(label_values(t, {x, {}}), (std::vector<std::int32_t>{0, 0, 0, 1, 1}));
  // With flags, a zero that is not a collision is binned; a colliding 0.01 is class 0.
  const std::vector<std::uint8_t> flags{0, 0, 0, 0, 1};
  BinOptions o;
  o.method = BinMethod::kPercentile;
  o.classes = 3;
  const MetricColumn column{x, flags};
  const Binning p = bin_metric(column, o, "test");
  EXPECT_EQ(label_values(p, column), (std::vector<std::int32_t>{1, 1, 2, 2, 0}));
}

TEST(QualityBins, NonFiniteValuesAreCountedAndLabelledMinusOne) {
  std::vector<double> x = skewed_metric(100, 5);
  x[3] = NAN;
  x[7] = INFINITY;
  const Binning b = bin(x, BinMethod::kJenks);
  EXPECT_EQ(b.nonfinite, 2u);
  std::size_t counted = 0;
  for (auto c : b.counts) counted += c;
  EXPECT_EQ(counted, 98u);
  EXPECT_EQ(label_values(b, {x, {}})[3], -1);
  const std::vector<double> none{NAN, NAN};
  EXPECT_THROW(bin(none, BinMethod::kJenks), Error);
}

TEST(QualityBins, MoreClassesThanDistinctValuesLeaveUpperClassesEmpty) {
  const std::vector<double> x{0.0, 0.001, 0.001, 0.003};
  const Binning b = bin(x, BinMethod::kJenks);
  EXPECT_EQ(b.edges, (std::vector<double>{0.002}));  // midway between the two classes
  EXPECT_EQ(b.counts, (std::vector<std::size_t>{1, 2, 1, 0, 0, 0}));
  EXPECT_TRUE(std::isnan(b.means[5]));
  EXPECT_EQ(b.classes_possible, 3);  // class 0 and the two distinct values
  ASSERT_EQ(b.warnings.size(), 1u);
  EXPECT_NE(b.warnings[0].find("only 3"), std::string::npos) << b.warnings[0];
}

// Every method says how many classes its values can fill, and warns only where that is fewer
// than asked: 3 distinct values (class 0 and two) for 6 classes; the threshold's 2 are possible.
TEST(QualityBins, EveryMethodSaysHowManyClassesArePossible) {
  const std::vector<double> x{0.0, 0.001, 0.004, 0.001, 0.0, 0.004, NAN};
  for (BinMethod method : all_bin_methods()) {
    const Binning b = bin(x, method);
    const bool threshold = method == BinMethod::kThreshold;
    EXPECT_EQ(b.classes_possible, threshold ? 2 : 3) << bin_method_name(method);
    EXPECT_EQ(b.warnings.size(), threshold ? 0u : 1u) << bin_method_name(method);
    EXPECT_TRUE(bin(x, method, 3).warnings.empty()) << bin_method_name(method);
  }
  // z-scores -0.69 (four times), 0.96 and 1.79: clipped at 0.9 sigma the last two are one.
  const std::vector<double> y{0.001, 0.001, 0.001, 0.001, 0.003, 0.004};
  BinOptions clipped;
  EXPECT_EQ(bin_metric({y, {}}, clipped, "test").classes_possible, 4);
  clipped.clip_sigma = 0.9;
  EXPECT_EQ(bin_metric({y, {}}, clipped, "test").classes_possible, 3);
  // One distinct value cannot fill the threshold's two classes.
  const std::vector<double> same{0.003, 0.003};
  const Binning t = bin(same, BinMethod::kThreshold);
  EXPECT_EQ(t.classes_possible, 1);
  EXPECT_EQ(t.warnings.size(), 1u);
  EXPECT_EQ(bin(skewed_metric(1000, 5), BinMethod::kJenks).classes_possible, 6);
}

TEST(QualityBins, EdgeStabilityTellsSeparatedFromSmearedData) {
  BinOptions o;
  o.method = BinMethod::kJenks;
  o.classes = 4;
  // Three tight, far apart groups: the edges never move.
  std::vector<double> groups;
  for (int i = 0; i < 900; ++i) groups.push_back((1 + i % 3) * 1e-3 + (i % 7) * 1e-7);
  RandomStream random(1);
  const MetricColumn g{groups, {}};
  const EdgeStability stable = edge_stability(g, o, bin_metric(g, o, "t"), random, 8, 500);
  EXPECT_EQ(stable.label_change, 0.0);
  EXPECT_EQ(stable.share_near_edges, 0.0);
  // A smooth uniform spread: edges wander with the resample and labels change.
  std::vector<double> smooth;
  for (int i = 1; i <= 3000; ++i) smooth.push_back(i * 1e-6);
  const MetricColumn s{smooth, {}};
  const EdgeStability fragile = edge_stability(s, o, bin_metric(s, o, "t"), random, 8, 300);
  EXPECT_GT(fragile.label_change, 0.0);
  EXPECT_GE(fragile.label_change_max, fragile.label_change);
  EXPECT_GT(fragile.share_near_edges, 0.02);  // 1 % of the range either side of two edges
  EXPECT_EQ(fragile.sample_size, 300u);
}

TEST(QualityBins, MethodNamesAndBadOptions) {
  for (BinMethod m : all_bin_methods()) EXPECT_EQ(parse_bin_method(bin_method_name(m), "t"), m);
  EXPECT_THROW(parse_bin_method("kmeans", "t"), Error);
  BinOptions o;
  o.classes = 1;
  EXPECT_THROW(o.validate("t"), Error);
}

}  // namespace
}  // namespace graspscope::sessions
