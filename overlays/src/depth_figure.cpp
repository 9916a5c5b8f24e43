#include "graspscope/overlays/depth_figure.hpp"

#include <cairo.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "cairo_image.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/colormap.hpp"

namespace graspscope::overlays {
namespace {

constexpr int kPanelWidth = 130;  // pixels right of the image for the colour bar and its labels
constexpr double kFontSize = 13.0;

// Tick step of 1, 2 or 5 times a power of ten giving about five ticks.
double tick_step(double span) {
  const double raw = span / 5.0;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (raw <= m * power) return m * power;
  }
  return 10.0 * power;
}

}  // namespace

void write_depth_figure(const cv::Mat& depth, const std::filesystem::path& png,
                        const DepthFigureOptions& options) {
  GS_CHECK(depth.type() == CV_32FC1, "depth must be float32");
  const Colormap map = Colormap::named(options.colormap);
  auto [lo, hi] = depth_range(depth);
  if (options.min_depth) lo = *options.min_depth;
  if (options.max_depth) hi = *options.max_depth;
  if (hi - lo < 1e-6) hi = lo + 1e-3;

  const int width = depth.cols + kPanelWidth, height = std::max(depth.rows, 220);
  const Surface owner = make_surface(width, height);
  cairo_surface_t* surface = owner.get();
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  // The image, pixel for pixel.
  // Bindings captured by copy: clang 14 (the fuzz build's) cannot capture them by reference.
  put_pixels(surface, depth.rows, depth.cols, [&, lo = lo, hi = hi](int r, int c) {
    const float d = depth.at<float>(r, c);
    return d > 0 ? map.at((d - lo) / (hi - lo)) : kNoReturnColor;
  });

  // Colour bar: near (lo) at the top, far (hi) at the bottom, ticks in metres.
  const double bar_x = depth.cols + 14, bar_w = 18, bar_top = 28, bar_bottom = height - 64;
  for (int y = static_cast<int>(bar_top); y < static_cast<int>(bar_bottom); ++y) {
    set_source(cr, map.at((y - bar_top) / (bar_bottom - bar_top)));
    cairo_rectangle(cr, bar_x, y, bar_w, 1);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, bar_x + 0.5, bar_top + 0.5, bar_w, bar_bottom - bar_top);
  cairo_stroke(cr);

  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, kFontSize);
  const double step = tick_step(hi - lo);
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9; t += step) {
    const double y = bar_top + (t - lo) / (hi - lo) * (bar_bottom - bar_top);
    cairo_move_to(cr, bar_x + bar_w, y + 0.5);
    cairo_line_to(cr, bar_x + bar_w + 5, y + 0.5);
    cairo_stroke(cr);
    char label[32];
    std::snprintf(label, sizeof label, "%.*f", decimals, t);
    cairo_move_to(cr, bar_x + bar_w + 8, y + kFontSize * 0.35);
    cairo_show_text(cr, label);
  }
  cairo_move_to(cr, bar_x - 6, bar_top - 10);
  cairo_show_text(cr, "depth (m)");

  // Legend swatch for pixels without a return.
  const double swatch_y = bar_bottom + 22;
  set_source(cr, kNoReturnColor);
  cairo_rectangle(cr, bar_x, swatch_y, bar_w, 14);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, bar_x + bar_w + 8, swatch_y + 12);
  cairo_show_text(cr, "no return");

  cairo_destroy(cr);
  write_surface_png(surface, png);
}

}  // namespace graspscope::overlays
