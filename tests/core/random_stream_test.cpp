#include "graspscope/core/random_stream.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace graspscope {
namespace {

TEST(RandomStream, SameSeedSameNumbers) {
  RandomStream a(42), b(42), c(43);
  for (int i = 0; i < 10; ++i) {
    const double x = a.uniform(0, 1);
    EXPECT_EQ(x, b.uniform(0, 1));
    EXPECT_NE(x, c.uniform(0, 1));
  }
}

TEST(RandomStream, SubstreamsAreReproducibleAndDistinct) {
  const RandomStream root(7);
  RandomStream s0 = root.substream(0), s0_again = root.substream(0), s1 = root.substream(1);
  const double x = s0.normal(0, 1);
  EXPECT_EQ(x, s0_again.normal(0, 1));
  EXPECT_NE(x, s1.normal(0, 1));
  RandomStream nested = root.substream(0).substream(0);
  EXPECT_NE(root.substream(0).normal(0, 1), nested.normal(0, 1));
}

TEST(RandomStream, GammaHasItsMoments) {
  RandomStream random(1);
  const int n = 20000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    const double g = random.gamma(1000.0, 0.001);
    sum += g;
    sum_sq += g * g;
  }
  const double mean = sum / n, variance = sum_sq / n - mean * mean;
  EXPECT_NEAR(mean, 1.0, 0.002);                 // k theta
  EXPECT_NEAR(variance, 1000.0 * 1e-6, 0.0001);  // k theta^2
}

}  // namespace
}  // namespace graspscope
