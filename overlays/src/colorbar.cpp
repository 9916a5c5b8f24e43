#include <algorithm>
#include <cmath>

#include "chart.hpp"
#include "text_block.hpp"

namespace graspscope::overlays {
namespace {

constexpr double kTickFont = 9, kLabelFont = 10;
constexpr double kTickLength = 3, kTickPad = 5, kLabelPad = 10;  // right of the bar
constexpr double kTickSpacing = 1.4;  // tick labels at least this many of their heights apart

TextStyle tick_style(double font_pt) { return TextStyle{font_pt > 0 ? font_pt : kTickFont}; }
TextStyle label_style(double font_pt) { return TextStyle{font_pt > 0 ? font_pt : kLabelFont}; }

// As many ticks as the bar's height holds apart, 6 at most, 2 at least.
std::vector<Tick> bar_ticks(double lo, double hi, double height, double font_pt) {
  const double tick_h = measure_text("0", tick_style(font_pt)).height();
  const int most = std::clamp(static_cast<int>(height / (kTickSpacing * tick_h)) + 1, 2, 6);
  return linear_ticks(lo, hi, most);
}

// Of the most ticks a bar has, whatever its height: its labels' room does not step with it.
double widest_tick_label(double lo, double hi, double font_pt) {
  double widest = 0;
  for (const Tick& t : linear_ticks(lo, hi, 6))
    widest = std::max(widest, measure_text(t.label, tick_style(font_pt)).width);
  return widest;
}

// The label's lines along the bar, reading upwards: wrapped to the bar's height (a longer word
// is a line of its own).
std::vector<std::string> label_lines(const std::string& label, double height, double font_pt,
                                     bool wrap) {
  if (!wrap) return {label};
  return wrap_text(label, label_style(font_pt), std::max(height, 1.0));
}

}  // namespace

Rect colorbar_labels_box(const Rect& bar, double lo, double hi, const std::string& label,
                         double font_pt, bool wrap) {
  const double tick_h = measure_text("0", tick_style(font_pt)).height();
  const std::vector<std::string> lines = label_lines(label, bar.height, font_pt, wrap);
  double longest = 0;
  for (const std::string& line : lines)
    longest = std::max(longest, measure_text(line, label_style(font_pt)).width);
  const double line_h = kLineSpacing * label_style(font_pt).size_pt;
  const double across =
      measure_text("0", label_style(font_pt)).height() + (lines.size() - 1) * line_h;
  const double top = std::min(bar.y - tick_h / 2, bar.y + bar.height / 2 - longest / 2);
  const double bottom =
      std::max(bar.y + bar.height + tick_h / 2, bar.y + bar.height / 2 + longest / 2);
  return {bar.x + bar.width, top, kLabelPad + widest_tick_label(lo, hi, font_pt) + across,
          bottom - top};
}

void draw_colorbar(Canvas& canvas, const Rect& bar, const Colormap& map, double lo, double hi,
                   const std::string& label, double font_pt, bool wrap) {
  constexpr int kSteps = 256;
  for (int i = 0; i < kSteps; ++i) {
    const double y0 = bar.y + bar.height * (1.0 - static_cast<double>(i + 1) / kSteps);
    canvas.fill_rect({bar.x, y0, bar.width, bar.height / kSteps + 0.25},
                     map.at((i + 0.5) / kSteps));
  }
  canvas.mark(BoxKind::kColorbar, bar, label);
  const Rgb black{0, 0, 0};
  const double x1 = bar.x + bar.width, y1 = bar.y + bar.height;
  canvas.stroke_line(bar.x, bar.y, x1, bar.y, black, 0.6);
  canvas.stroke_line(bar.x, y1, x1, y1, black, 0.6);
  canvas.stroke_line(bar.x, bar.y, bar.x, y1, black, 0.6);
  canvas.stroke_line(x1, bar.y, x1, y1, black, 0.6);
  TextStyle tick = tick_style(font_pt);
  tick.v_align = VAlign::kCenter;
  const std::vector<Tick> ticks = bar_ticks(lo, hi, bar.height, font_pt);
  for (const Tick& t : ticks) {
    if (t.label.empty()) continue;
    const double y = y1 - bar.height * (t.value - lo) / (hi - lo);
    canvas.stroke_line(x1, y, x1 + kTickLength, y, black, 0.6);
    canvas.draw_text(x1 + kTickPad, y, t.label, tick);
  }
  TextStyle side = label_style(font_pt);
  side.h_align = HAlign::kCenter;
  side.v_align = VAlign::kTop;
  side.angle_deg = 90;
  const double line_h = kLineSpacing * side.size_pt;
  const std::vector<std::string> lines = label_lines(label, bar.height, font_pt, wrap);
  for (std::size_t i = 0; i < lines.size(); ++i)
    canvas.draw_text(x1 + kLabelPad + widest_tick_label(lo, hi, font_pt) + i * line_h,
                     bar.y + bar.height / 2, lines[i], side);
}

}  // namespace graspscope::overlays
