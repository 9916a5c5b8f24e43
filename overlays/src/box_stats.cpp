#include "box_stats.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "graspscope/core/error.hpp"

namespace graspscope::overlays {
namespace {

// numpy's linear method on sorted values: the point at (n - 1) * percent / 100 between ranks.
double sorted_percentile(const std::vector<double>& sorted, double percent) {
  const double h = (static_cast<double>(sorted.size()) - 1) * percent / 100;
  const auto below = static_cast<std::size_t>(std::floor(h));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (h - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

}  // namespace

double percentile(std::span<const double> values, double percent) {
  GS_CHECK(!values.empty(), "a percentile of no values");
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  return sorted_percentile(sorted, percent);
}

BoxStats box_stats(std::span<const double> values) {
  GS_CHECK(!values.empty(), "box statistics of no values");
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  BoxStats s;
  s.q1 = sorted_percentile(sorted, 25);
  s.median = sorted_percentile(sorted, 50);
  s.q3 = sorted_percentile(sorted, 75);
  const double reach = 1.5 * (s.q3 - s.q1);
  // The furthest values within reach, or the quartile where none lies beyond it on that side
  // (matplotlib: whislo = q1 when min(x >= q1 - reach) > q1).
  const auto low = std::lower_bound(sorted.begin(), sorted.end(), s.q1 - reach);
  s.whisker_low = low == sorted.end() || *low > s.q1 ? s.q1 : *low;
  const auto high = std::upper_bound(sorted.begin(), sorted.end(), s.q3 + reach);
  s.whisker_high = high == sorted.begin() || *(high - 1) < s.q3 ? s.q3 : *(high - 1);
  return s;
}

}  // namespace graspscope::overlays
