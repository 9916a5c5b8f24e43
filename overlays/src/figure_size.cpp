#include "graspscope/overlays/figure_size.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"

namespace graspscope::overlays {
namespace {

// The smallest page any knob gives is the text and margins alone (the knob near 0): the size
// named is what the figure needs at the least, rounded up to a tenth of an inch.
std::string size_error(std::span<const double> size, const PageSize& least) {
  char text[160];
  const double w = std::ceil(least.width_pt / kPointsPerInch * 10) / 10;
  const double h = std::ceil(least.height_pt / kPointsPerInch * 10) / 10;
  if (size.size() == 2)
    std::snprintf(text, sizeof text,
                  "size: the figure's text and margins do not fit %g x %g in; the smallest size "
                  "that holds them is %g,%g",
                  size[0], size[1], std::max(w, size[0]), std::max(h, size[1]));
  else
    std::snprintf(text, sizeof text,
                  "size: the figure's text and margins do not fit %g in wide; the smallest width "
                  "that holds them is %g",
                  size[0], w);
  return text;
}

}  // namespace

double fit_to_size(const MeasurePage& measure, double knob, std::span<const double> size,
                   double dpi) {
  if (size.empty() || size.size() > 2 || !(size[0] > 0) || (size.size() == 2 && !(size[1] > 0)))
    throw Error("size: expected W or W,H in inches, positive");
  // How far the page at knob k overshoots the size, max(w / W, h / H) - 1, in the pixels the
  // PNG would have; it fits at 0.2 % over or less. Text keeps its size in points, so this is
  // affine in k only nearly, and it steps where a legend wraps: a secant search from the
  // figure's own knob, then halving between the largest knob found to fit and the smallest found
  // not to.
  constexpr double kFits = 0.002, kClose = 0.005;
  double fit = 0, fit_overshoot = -1, too_big = 0;  // knobs: 0 until found
  const auto try_knob = [&](double k) {
    const PageSize page = measure(k);
    double ratio = png_pixels(page.width_pt / kPointsPerInch, dpi) / dpi / size[0];
    if (size.size() == 2)
      ratio = std::max(ratio, png_pixels(page.height_pt / kPointsPerInch, dpi) / dpi / size[1]);
    const double overshoot = ratio - 1;
    if (overshoot <= kFits && k > fit) fit = k, fit_overshoot = overshoot;
    if (overshoot > kFits && (too_big == 0 || k < too_big)) too_big = k;
    return overshoot;
  };
  double k0 = knob, g0 = try_knob(k0);
  double k1 = k0 / (1 + g0);
  for (int pass = 0; pass < 6 && fit_overshoot < -kClose; ++pass) {
    const double g1 = try_knob(k1);
    if (g1 == g0) break;
    const double next = k1 - g1 * (k1 - k0) / (g1 - g0);
    k0 = k1, g0 = g1;
    k1 = next > 0 ? next : k1 / (1 + g1);
  }
  for (int pass = 0; fit == 0; ++pass) {  // nothing fits yet: smaller until something does
    if (pass == 8) throw Error(size_error(size, measure(knob * 1e-4)));
    k1 = (too_big > 0 ? too_big : knob) / 2;
    try_knob(k1);
  }
  for (int pass = 0; pass < 12 && fit_overshoot < -kClose && too_big > fit * (1 + kFits); ++pass)
    try_knob((fit + too_big) / 2);
  return fit;
}

}  // namespace graspscope::overlays
