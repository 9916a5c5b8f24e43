// A metric column stored as float32 while every value is one exactly, widened to float64 at the
// first that is not, with every value read back exactly either way; binning is the same on
// either storage.
#include "graspscope/sessions/metric_values.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "graspscope/sessions/quality_bins.hpp"

namespace graspscope::sessions {
namespace {

TEST(MetricValues, Float32ValuesStayFloat32AndReadBackExactly) {
  const float denormal = std::numeric_limits<float>::denorm_min();
  const std::vector<double> x{0.0,      -0.0,      0.5, std::numeric_limits<float>::max(), denormal,
                              INFINITY, -INFINITY, NAN, static_cast<double>(0.1f)};
  const MetricValues v(x);
  EXPECT_TRUE(v.is_float32());
  ASSERT_EQ(v.size(), x.size());
  ASSERT_EQ(v.floats().size(), x.size());
  EXPECT_TRUE(v.doubles().empty());
  for (std::size_t i = 0; i + 2 < x.size(); ++i) EXPECT_EQ(v[i], x[i]) << i;
  EXPECT_TRUE(std::signbit(v[1]));
  EXPECT_TRUE(std::isnan(v[7]));
  EXPECT_EQ(v[8], static_cast<double>(0.1f));
}

TEST(MetricValues, TheFirstValueThatIsNotFloat32WidensEveryValue) {
  MetricValues v(std::vector<double>{0.25, static_cast<double>(0.1f)});
  ASSERT_TRUE(v.is_float32());
  // 0.1 lies between two float32 values, 1e300 beyond their range, 2^-160 below it.
  for (const double wide : {0.1, 1e300, std::ldexp(1.0, -160)}) {
    MetricValues w = v;
    w.append(std::vector<double>{0.5, wide, 0.75});
    EXPECT_FALSE(w.is_float32()) << wide;
    EXPECT_TRUE(w.floats().empty());
    const std::span<const double> d = w.doubles();
    EXPECT_EQ(std::vector<double>(d.begin(), d.end()),
              (std::vector<double>{0.25, static_cast<double>(0.1f), 0.5, wide, 0.75}));
  }
  // Float32 values after the widening are stored as doubles too.
  MetricValues w = v;
  w.append(std::vector<double>{0.1});
  w.append(std::vector<double>{0.5});
  EXPECT_EQ(w.size(), 4u);
  EXPECT_EQ(w[3], 0.5);
  EXPECT_FALSE(w.is_float32());
}

TEST(MetricValues, AppendMoveDownAndTruncate) {
  MetricValues narrow(std::vector<double>{1, 2, 3}), wide(std::vector<double>{0.1, 0.2});
  MetricValues both = narrow;
  both.append(wide);
  EXPECT_FALSE(both.is_float32());
  EXPECT_EQ(both, MetricValues(std::vector<double>{1, 2, 3, 0.1, 0.2}));
  MetricValues again = narrow;
  again.append(narrow);
  EXPECT_TRUE(again.is_float32());
  EXPECT_EQ(again, MetricValues(std::vector<double>{1, 2, 3, 1, 2, 3}));
  for (MetricValues* v : {&both, &again}) {
    const double fourth = (*v)[3], fifth = (*v)[4];
    v->move_down(3, 2, 1);  // drop values 1 and 2, as the audit drops a shard
    v->truncate(3);
    EXPECT_EQ(*v, MetricValues(std::vector<double>{1, fourth, fifth}));
  }
  EXPECT_NE(narrow, MetricValues(std::vector<double>{1, 2}));
  EXPECT_NE(narrow, MetricValues(std::vector<double>{1, 2, 4}));
}

// Every method bins a float32 column stored as float32 as it bins the same values as doubles.
TEST(MetricValues, BinningIsTheSameOnEitherStorage) {
  std::mt19937_64 random(3);
  std::gamma_distribution<float> gamma(1.5f, 0.001f);
  std::vector<double> x(20000);
  std::vector<std::uint8_t> collided(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    collided[i] = i % 7 == 0;
    x[i] = collided[i] ? 0.0 : static_cast<double>(gamma(random));
  }
  x[5] = NAN;
  const MetricValues stored(x);
  ASSERT_TRUE(stored.is_float32());
  const MetricColumn as_doubles(x, collided), as_floats(stored, collided);
  ASSERT_EQ(as_floats.size(), x.size());
  for (BinMethod method : all_bin_methods()) {
    BinOptions o;
    o.method = method;
    const Binning a = bin_metric(as_doubles, o, "doubles"), b = bin_metric(as_floats, o, "floats");
    EXPECT_EQ(a.edges, b.edges) << bin_method_name(method);
    EXPECT_EQ(a.counts, b.counts) << bin_method_name(method);
    EXPECT_EQ(a.within_ss, b.within_ss) << bin_method_name(method);
    EXPECT_EQ(a.gvf, b.gvf) << bin_method_name(method);
    EXPECT_EQ(label_values(a, as_doubles), label_values(b, as_floats)) << bin_method_name(method);
  }
}

}  // namespace
}  // namespace graspscope::sessions
