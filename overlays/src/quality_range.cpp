#include "graspscope/overlays/quality_range.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "figure_parts.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::overlays {

DrawnRange drawn_range(const QualityRange& range, std::span<const double> e) {
  if (!range.fit_to_data) {
    if (!(std::isfinite(range.vmin) && std::isfinite(range.vmax) && range.vmin < range.vmax))
      throw Error(format("the colour range of E must have vmin < vmax, both finite; got %g to %g",
                         range.vmin, range.vmax));
    return {range.vmin, range.vmax, "expected quality"};
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : e)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(lo <= hi)) lo = 0, hi = 1;
  if (hi - lo < 0.01) lo -= 0.005, hi += 0.005;
  return {lo, hi, "expected quality (range fitted to the data)"};
}

}  // namespace graspscope::overlays
