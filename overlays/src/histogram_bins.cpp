#include <algorithm>
#include <cmath>

#include "chart.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::overlays {

std::vector<double> histogram_counts(std::span<const double> values,
                                     std::span<const double> edges) {
  GS_CHECK(edges.size() >= 2 && std::is_sorted(edges.begin(), edges.end()),
           "histogram edges must be ascending, at least two");
  std::vector<double> counts(edges.size() - 1, 0.0);
  for (double v : values) {
    if (!(v >= edges.front() && v <= edges.back())) continue;
    auto bin =
        static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), v) - edges.begin()) -
        1;
    counts[std::min(bin, counts.size() - 1)] += 1;
  }
  return counts;
}

std::vector<double> linear_edges(double lo, double hi, int bins) {
  GS_CHECK(bins >= 1 && lo < hi, "linear_edges needs bins >= 1 and lo < hi");
  std::vector<double> edges(bins + 1);
  for (int i = 0; i <= bins; ++i) edges[i] = lo + (hi - lo) * i / bins;
  edges.back() = hi;
  return edges;
}

std::vector<double> log_edges(double lo, double hi, int bins) {
  GS_CHECK(bins >= 1 && lo > 0 && lo < hi, "log_edges needs bins >= 1 and 0 < lo < hi");
  std::vector<double> edges(bins + 1);
  const double a = std::log10(lo), b = std::log10(hi);
  for (int i = 0; i <= bins; ++i) edges[i] = std::pow(10.0, a + (b - a) * i / bins);
  edges.front() = lo;
  edges.back() = hi;
  return edges;
}

}  // namespace graspscope::overlays
