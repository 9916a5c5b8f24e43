#include "scale_bar.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "figure_parts.hpp"

namespace graspscope::overlays {
namespace {

constexpr double kShare = 0.2;  // of the panel's width the bar aims at
constexpr double kLabelFont = 8;
constexpr double kInset = 4, kPad = 3, kGap = 1.5, kThickness = 2.5;  // points
constexpr Rgb kInk{25, 25, 25};
constexpr double kPlateAlpha = 0.8;  // white, over whatever the corner shows

std::string length_label(double metres) {
  char text[32];
  if (metres < 0.01)
    std::snprintf(text, sizeof text, "%g mm", metres * 1e3);
  else if (metres < 1)
    std::snprintf(text, sizeof text, "%g cm", metres * 1e2);
  else
    std::snprintf(text, sizeof text, "%g m", metres);
  return text;
}

}  // namespace

std::optional<double> median_return_depth(const cv::Mat& depth, const cv::Rect& crop) {
  const cv::Rect r = crop & cv::Rect(0, 0, depth.cols, depth.rows);
  std::vector<float> returns;
  returns.reserve(static_cast<std::size_t>(std::max(r.area(), 0)));
  for (int y = r.y; y < r.y + r.height; ++y) {
    const float* row = depth.ptr<float>(y);
    for (int x = r.x; x < r.x + r.width; ++x)
      if (std::isfinite(row[x]) && row[x] > 0) returns.push_back(row[x]);
  }
  if (returns.empty()) return std::nullopt;
  const auto mid = returns.begin() + static_cast<std::ptrdiff_t>(returns.size() / 2);
  std::nth_element(returns.begin(), mid, returns.end());
  if (returns.size() % 2 == 1) return *mid;
  return (static_cast<double>(*std::max_element(returns.begin(), mid)) + *mid) / 2;
}

ScaleBar round_scale_bar(double points_per_metre, double width_pt) {
  const double target = kShare * width_pt / points_per_metre;  // metres
  const double decade = std::floor(std::log10(target));
  ScaleBar best;
  double best_miss = std::numeric_limits<double>::infinity();
  for (double e = decade - 1; e <= decade + 1; ++e)
    for (const double mantissa : {1.0, 2.0, 5.0}) {
      const double metres = mantissa * std::pow(10.0, e);
      const double miss = std::abs(std::log(metres / target));
      if (miss < best_miss) best_miss = miss, best.metres = metres;
    }
  best.label = length_label(best.metres);
  best.bar.width = best.metres * points_per_metre;
  return best;
}

std::optional<ScaleBar> draw_scale_bar(Canvas& canvas, const Rect& panel, const cv::Mat& depth,
                                       const cv::Rect& crop, double scale,
                                       const render::CameraIntrinsics& k, double font_pt) {
  const std::optional<double> z = median_return_depth(depth, crop);
  if (!z || !(scale > 0) || !(k.fx > 0)) return std::nullopt;
  // fx * L / Z image pixels for L metres at the median depth Z, times the panel's scale.
  ScaleBar bar = round_scale_bar(k.fx / *z * scale, panel.width);
  const TextStyle label{.size_pt = font_pt > 0 ? font_pt : kLabelFont,
                        .color = kInk,
                        .h_align = HAlign::kCenter,
                        .v_align = VAlign::kTop,
                        .within = true};  // on its plate, inside the panel
  const TextSize text = measure_text(bar.label, label);
  const double plate_w = std::max(bar.bar.width, text.width) + 2 * kPad;
  const double plate_h = kPad + text.height() + kGap + kThickness + kPad;
  if (plate_w + 2 * kInset > panel.width || plate_h + 2 * kInset > panel.height)
    return std::nullopt;
  const Rect plate{panel.x + panel.width - kInset - plate_w,
                   panel.y + panel.height - kInset - plate_h, plate_w, plate_h};
  cairo_t* cr = canvas.cr();
  cairo_save(cr);
  cairo_set_source_rgba(cr, 1, 1, 1, kPlateAlpha);
  cairo_rectangle(cr, plate.x, plate.y, plate.width, plate.height);
  cairo_fill(cr);
  cairo_restore(cr);
  const double dpi = canvas.dpi();
  const double left = snapped(plate.x + (plate_w - bar.bar.width) / 2, dpi);
  const double top = snapped(plate.y + plate_h - kPad - kThickness, dpi);
  bar.bar = {left, top, snapped(left + bar.bar.width, dpi) - left,
             snapped(top + kThickness, dpi) - top};
  canvas.fill_rect(bar.bar, kInk);
  canvas.draw_text(plate.x + plate_w / 2, plate.y + kPad, bar.label, label);
  return bar;
}

}  // namespace graspscope::overlays
