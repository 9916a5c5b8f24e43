#include <algorithm>

#include "chart.hpp"

namespace graspscope::overlays {
namespace {

constexpr double kTickFont = 9, kLabelFont = 10;
constexpr double kTickLength = 3, kTickPad = 5, kLabelPad = 10;  // right of the bar

// The tick labels' and the label's sizes: the bar's own, or font_pt and 10/9 of it.
double tick_font(double font_pt) { return font_pt > 0 ? font_pt : kTickFont; }
double label_font(double font_pt) {
  return font_pt > 0 ? font_pt * kLabelFont / kTickFont : kLabelFont;
}

double widest_tick_label(double lo, double hi, double font_pt) {
  double widest = 0;
  for (const Tick& t : linear_ticks(lo, hi, 6))
    widest = std::max(widest, measure_text(t.label, {tick_font(font_pt)}).width);
  return widest;
}

}  // namespace

Rect colorbar_labels_box(const Rect& bar, double lo, double hi, const std::string& label,
                         double font_pt) {
  const double tick_h = measure_text("0", {tick_font(font_pt)}).height();
  const TextSize text = measure_text(label, {label_font(font_pt)});
  const double top = std::min(bar.y - tick_h / 2, bar.y + bar.height / 2 - text.width / 2);
  const double bottom =
      std::max(bar.y + bar.height + tick_h / 2, bar.y + bar.height / 2 + text.width / 2);
  return {bar.x + bar.width, top, kLabelPad + widest_tick_label(lo, hi, font_pt) + text.height(),
          bottom - top};
}

void draw_colorbar(Canvas& canvas, const Rect& bar, const Colormap& map, double lo, double hi,
                   const std::string& label, double font_pt) {
  constexpr int kSteps = 256;
  for (int i = 0; i < kSteps; ++i) {
    const double y0 = bar.y + bar.height * (1.0 - static_cast<double>(i + 1) / kSteps);
    canvas.fill_rect({bar.x, y0, bar.width, bar.height / kSteps + 0.25},
                     map.at((i + 0.5) / kSteps));
  }
  const Rgb black{0, 0, 0};
  const double x1 = bar.x + bar.width, y1 = bar.y + bar.height;
  canvas.stroke_line(bar.x, bar.y, x1, bar.y, black, 0.6);
  canvas.stroke_line(bar.x, y1, x1, y1, black, 0.6);
  canvas.stroke_line(bar.x, bar.y, bar.x, y1, black, 0.6);
  canvas.stroke_line(x1, bar.y, x1, y1, black, 0.6);
  TextStyle tick{tick_font(font_pt)};
  tick.v_align = VAlign::kCenter;
  for (const Tick& t : linear_ticks(lo, hi, 6)) {
    if (t.label.empty()) continue;
    const double y = y1 - bar.height * (t.value - lo) / (hi - lo);
    canvas.stroke_line(x1, y, x1 + kTickLength, y, black, 0.6);
    canvas.draw_text(x1 + kTickPad, y, t.label, tick);
  }
  TextStyle side{label_font(font_pt)};
  side.h_align = HAlign::kCenter;
  side.v_align = VAlign::kTop;
  side.angle_deg = 90;
  canvas.draw_text(x1 + kLabelPad + widest_tick_label(lo, hi, font_pt), bar.y + bar.height / 2,
                   label, side);
}

}  // namespace graspscope::overlays
