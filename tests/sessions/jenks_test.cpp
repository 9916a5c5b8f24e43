// Exact Jenks against a plain O(k n^2) dynamic programme over the raw values (no collapsing of
// ties, no divide and conquer) on many random small cases, with ties, constant arrays and more
// classes than distinct values.
#include "jenks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "graspscope/core/parallel.hpp"

namespace graspscope::sessions {
namespace {

double ssq(const std::vector<double>& x, std::size_t j, std::size_t i) {
  double mean = 0.0;
  for (std::size_t t = j; t <= i; ++t) mean += x[t];
  mean /= static_cast<double>(i - j + 1);
  double s = 0.0;
  for (std::size_t t = j; t <= i; ++t) s += (x[t] - mean) * (x[t] - mean);
  return s;
}

// The least within-class sum of squares of k non-empty contiguous classes of sorted x.
double brute_force(const std::vector<double>& x, int k) {
  const std::size_t n = x.size();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> d(k, std::vector<double>(n, inf));
  for (std::size_t i = 0; i < n; ++i) d[0][i] = ssq(x, 0, i);
  for (int q = 1; q < k; ++q)
    for (std::size_t i = q; i < n; ++i)
      for (std::size_t j = q; j <= i; ++j)
        d[q][i] = std::min(d[q][i], d[q - 1][j - 1] + ssq(x, j, i));
  return d[k - 1][n - 1];
}

// The within-class sum of squares of a partition, recomputed from the raw values.
double partition_ss(const std::vector<double>& x, const WeightedValues& v,
                    const JenksPartition& p) {
  double total = 0.0;
  for (std::size_t c = 0; c < p.starts.size(); ++c) {
    const double lo = v.values[p.starts[c]];
    const double hi = c + 1 < p.starts.size() ? v.values[p.starts[c + 1]] : INFINITY;
    const auto first = std::lower_bound(x.begin(), x.end(), lo) - x.begin();
    const auto last = std::lower_bound(x.begin(), x.end(), hi) - x.begin();
    total += ssq(x, first, last - 1);
  }
  return total;
}

TEST(Jenks, MatchesBruteForceOnRandomCases) {
  std::mt19937_64 random(21);
  for (int trial = 0; trial < 600; ++trial) {
    const std::size_t n = 1 + trial % 40;
    std::vector<double> x(n);
    const int mode = trial % 3;  // continuous, heavy ties, skewed like epsilon
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (double& v : x)
      v = mode == 0 ? u(random) : mode == 1 ? std::round(u(random) * 4) : std::pow(u(random), 4);
    std::sort(x.begin(), x.end());
    const WeightedValues v = collapse_sorted(x);
    for (int k = 1; k <= 7; ++k) {
      const JenksPartition p = exact_jenks(v, k);
      const int classes = std::min<int>(k, static_cast<int>(v.values.size()));
      ASSERT_EQ(static_cast<int>(p.starts.size()), classes);
      EXPECT_EQ(p.starts[0], 0u);
      for (std::size_t c = 1; c < p.starts.size(); ++c) EXPECT_GT(p.starts[c], p.starts[c - 1]);
      // With no more classes than distinct values, the raw-value programme is the reference.
      const double expected = brute_force(x, std::min<int>(classes, static_cast<int>(n)));
      EXPECT_NEAR(p.within_ss, expected, 1e-9 * (1 + expected)) << "trial " << trial << " k " << k;
      EXPECT_NEAR(partition_ss(x, v, p), p.within_ss, 1e-9 * (1 + expected));
    }
  }
}

// The same optimum on larger inputs with many ties, with SMAWK's parts made small so that the
// bisection above them runs too: the O(k n^2) programme over all-pairs sums of squares computed
// term by term is the reference.
TEST(Jenks, MatchesBruteForceWithTiesThroughTheBisection) {
  std::mt19937_64 random(99);
  for (int trial = 0; trial < 24; ++trial) {
    const std::size_t n = 60 + 7 * trial;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> x(n);
    const double levels = 3 + trial * 3;  // few distinct values up to many
    for (double& v : x) v = std::round(std::pow(u(random), 3) * levels) / levels;
    std::sort(x.begin(), x.end());
    std::vector<std::vector<double>> w(n, std::vector<double>(n, 0.0));
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = j; i < n; ++i) w[j][i] = ssq(x, j, i);
    const WeightedValues v = collapse_sorted(x);
    for (int k : {2, 3, 6, 9}) {
      const int classes = std::min<int>(k, static_cast<int>(v.values.size()));
      const double inf = std::numeric_limits<double>::infinity();
      std::vector<double> d(n), next(n);
      for (std::size_t i = 0; i < n; ++i) d[i] = w[0][i];
      for (int q = 1; q < classes; ++q) {
        std::fill(next.begin(), next.end(), inf);
        for (std::size_t i = q; i < n; ++i)
          for (std::size_t j = q; j <= i; ++j) next[i] = std::min(next[i], d[j - 1] + w[j][i]);
        d.swap(next);
      }
      for (std::size_t leaf : {std::size_t{1}, std::size_t{3}, std::size_t{16}, kJenksLeafRows}) {
        // One thread, and two (the first bisection's halves at once where it runs): the same
        // partition and sum bit for bit.
        set_thread_count(1);
        const JenksPartition p = exact_jenks(v, k, leaf);
        set_thread_count(2);
        const JenksPartition on_two = exact_jenks(v, k, leaf);
        set_thread_count(0);
        ASSERT_EQ(static_cast<int>(p.starts.size()), classes);
        EXPECT_NEAR(p.within_ss, d[n - 1], 1e-9 * (1 + d[n - 1]))
            << "trial " << trial << " k " << k << " leaf " << leaf;
        EXPECT_NEAR(partition_ss(x, v, p), d[n - 1], 1e-9 * (1 + d[n - 1]));
        EXPECT_EQ(on_two.starts, p.starts) << "trial " << trial << " k " << k << " leaf " << leaf;
        EXPECT_EQ(on_two.within_ss, p.within_ss);
      }
    }
  }
}

TEST(Jenks, SortValuesEqualsStdSort) {
  std::mt19937_64 random(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t n : {0, 10, 5000, 100000}) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i)
      x[i] = i % 7 == 0 ? 0.0 : i % 11 == 0 ? -0.0 : normal(random) * std::pow(10, i % 9 - 4.0);
    std::vector<double> expected = x;
    std::sort(expected.begin(), expected.end());
    sort_values(x);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(x[i], expected[i]) << "n " << n << " at " << i;
  }
  // Digits every key shares are skipped: values from float32 (29 zero low bits), one binade,
  // one value. Values a float32 holds sort as 32-bit keys: of both signs over many binades,
  // with zeros of both signs and subnormal floats; and one value that no float holds sends the
  // rest back to 64-bit keys.
  std::uniform_real_distribution<float> u(1.0f, 2.0f);
  for (int kind = 0; kind < 5; ++kind) {
    std::vector<double> x(50000);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const float f = static_cast<float>(normal(random) * std::pow(10, i % 9 - 4.0));
      x[i] = kind == 0     ? -u(random)
             : kind == 1   ? 1.0 + u(random) / 4
             : kind == 2   ? 0.5
             : i % 13 == 0 ? -0.0
             : i % 17 == 0 ? 0.0
             : i % 19 == 0 ? std::numeric_limits<float>::denorm_min() * static_cast<float>(i % 5)
                           : f;
    }
    if (kind == 4) x[x.size() / 2] = 1.0 + 1e-12;
    std::vector<double> expected = x;
    std::sort(expected.begin(), expected.end());
    sort_values(x);
    EXPECT_EQ(x, expected) << "kind " << kind;
  }
}

TEST(Jenks, ConstantAndTinyInputs) {
  const std::vector<double> constant(50, 0.25);
  const WeightedValues v = collapse_sorted(constant);
  ASSERT_EQ(v.values.size(), 1u);
  EXPECT_EQ(v.weights[0], 50.0);
  const JenksPartition p = exact_jenks(v, 5);
  EXPECT_EQ(p.starts.size(), 1u);  // one distinct value, one class
  EXPECT_EQ(p.within_ss, 0.0);
  EXPECT_TRUE(exact_jenks(collapse_sorted({}), 3).starts.empty());
  // Three well-separated groups are found exactly.
  const std::vector<double> groups{1, 1.1, 1.2, 5, 5.1, 9, 9.2, 9.3};
  const WeightedValues g = collapse_sorted(groups);
  EXPECT_EQ(exact_jenks(g, 3).starts, (std::vector<std::size_t>{0, 3, 5}));
}

}  // namespace
}  // namespace graspscope::sessions
