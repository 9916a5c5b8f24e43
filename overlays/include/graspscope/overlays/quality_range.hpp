// The range of expected quality E a figure's colour map spans: fixed (0 to 1 by default, or
// --vmin/--vmax), or fitted to the E drawn, the colour bar's label saying which.
#pragma once

#include <span>
#include <string>

#include "graspscope/overlays/export.hpp"

namespace graspscope::overlays {

struct QualityRange {
  double vmin = 0, vmax = 1;  // E = vmin takes the map's first colour, vmax its last
  bool fit_to_data = false;   // vmin, vmax: the smallest and the largest E drawn instead
};

// A range as drawn: E = v takes the map's colour at (v - lo) / (hi - lo), clamped to [0, 1].
struct DrawnRange {
  double lo = 0, hi = 1;
  std::string label;  // the colour bar's: "expected quality", "... (range fitted to the data)"
  double t(double e) const { return (e - lo) / (hi - lo); }
};

// Fitted: lo and hi the extremes of e (finite values), widened by 0.005 each way where they are
// less than 0.01 apart (and 0 to 1 when e holds none). Fixed: Error when vmin >= vmax or either
// is not finite.
GRASPSCOPE_OVERLAYS_API DrawnRange drawn_range(const QualityRange& range,
                                               std::span<const double> e);

}  // namespace graspscope::overlays
