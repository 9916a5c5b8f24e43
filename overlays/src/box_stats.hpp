// A box plot's statistics as matplotlib's boxplot computes them (cbook.boxplot_stats, whis=1.5):
// quartiles by numpy's linear percentile, whiskers at the furthest values within 1.5 IQR of the
// box.
#pragma once

#include <span>

#include "graspscope/overlays/export.hpp"

namespace graspscope::overlays {

struct BoxStats {
  double q1 = 0, median = 0, q3 = 0;
  double whisker_low = 0, whisker_high = 0;  // values of the data, or the quartile without one
};

// numpy.percentile(values, percent) with its default (linear) method; values not empty.
GRASPSCOPE_OVERLAYS_INTERNAL double percentile(std::span<const double> values, double percent);

// values: finite, not empty.
GRASPSCOPE_OVERLAYS_INTERNAL BoxStats box_stats(std::span<const double> values);

}  // namespace graspscope::overlays
