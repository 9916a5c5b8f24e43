#include "graspscope/overlays/strip_figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "box_stats.hpp"
#include "cairo_image.hpp"
#include "chart.hpp"
#include "figure_parts.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "text_block.hpp"

namespace graspscope::overlays {
namespace {

// Sizes in points; shares of a group's slot (1 between neighbouring groups).
constexpr double kNameFont = 9, kMinNameFont = 7, kUprightFont = 8, kCountFont = 8,
                 kMinCountFont = 5.5;
constexpr int kNameLines = 3;
constexpr double kNameTop = 7;          // under the axis: Axes' tick (3.5) and its pad (3.5)
constexpr double kUprightLength = 115;  // upright names are elided beyond (1.6 in)
constexpr double kOuterPad = 5, kCountGap = 3, kSlotGap = 4, kMinSlot = 24;
// The y label: set here rather than by the axes, so that it shrinks (then elides) to the plot's
// height, which names under the axis can make shorter than the label.
constexpr double kYLabelFont = 11, kMinYLabelFont = 7, kYLabelPad = 4;
// Half a box: a share of the slot, at most kMaxBoxHalf points (one group alone in a wide figure);
// the points spread over kSpread of it.
constexpr double kBoxHalf = 0.25, kMaxBoxHalf = 24, kSpread = 0.8, kPointRadius = 2.6;
// The page's width where the figure's is 0, inches.
constexpr double kGroupIn = 0.6, kMostGroupIn = 1.0, kAxisIn = 1.3, kLeastIn = 3.2,
                 kMostAutoIn = 12;
constexpr Rgb kBoxFill{236, 236, 236}, kBoxInk{70, 70, 70}, kMedian{0, 0, 0};
constexpr Rgb kPointEdge{50, 50, 50}, kCountInk{90, 90, 90};

void validate(const StripFigure& f, const std::filesystem::path& out) {
  if (f.groups.empty()) throw_file_error(out, "a strip figure needs a group");
  bool any = false;
  for (const StripGroup& g : f.groups) {
    for (double v : g.values)
      if (!std::isfinite(v))
        throw_file_error(
            out, format("group \"%s\" holds a value that is not finite (%g)", g.name.c_str(), v));
    any = any || !g.values.empty();
  }
  if (!any) throw_file_error(out, "a strip figure needs a value in some group");
  if (!(std::isfinite(f.y_min) && std::isfinite(f.y_max) && f.y_min < f.y_max))
    throw_file_error(out, format("y_min and y_max must be finite with y_min < y_max, got %g and %g",
                                 f.y_min, f.y_max));
  if (!(std::isfinite(f.width_in) && f.width_in >= 0))
    throw_file_error(out, format("width_in must be 0 or a positive number, got %g", f.width_in));
  if (!(std::isfinite(f.height_in) && f.height_in > 0))
    throw_file_error(out, format("height_in must be a positive number, got %g", f.height_in));
  if (!(std::isfinite(f.dpi) && f.dpi > 0))
    throw_file_error(out, format("dpi must be a positive number, got %g", f.dpi));
}

// The y axis: [y_min, y_max] widened to the values, padded so that points at the ends show whole.
std::pair<double, double> y_range(const StripFigure& f) {
  double lo = f.y_min, hi = f.y_max;
  for (const StripGroup& g : f.groups)
    for (double v : g.values) lo = std::min(lo, v), hi = std::max(hi, v);
  const double pad = 0.04 * (hi - lo);
  return {lo - pad, hi + pad};
}

// The sideways offset of a group's i-th point, in half box widths: the golden-ratio sequence
// (the first point in the middle), even for any count and the same for the same input.
double jitter(std::size_t i) {
  const double u = std::fmod(0.5 + static_cast<double>(i) * (std::numbers::phi - 1), 1.0);
  return (2 * u - 1) * kSpread;
}

// The figure laid out on a canvas: the axes (content, margins) and where the labels go.
struct Strip {
  Axes axes;
  StripFigureLayout layout;
  std::vector<TextBlock> names, counts;
  TextBlock y_label;
};

// Names across the axis, in one size for all (the largest from kNameFont down to kMinNameFont
// where each fits kNameLines lines of its slot unelided); none where some name does not fit.
std::optional<std::vector<TextBlock>> names_across(const StripFigure& f, double slot) {
  for (double size = kNameFont; size >= kMinNameFont; size -= 0.5) {
    std::vector<TextBlock> names;
    for (const StripGroup& g : f.groups) {
      TextStyle style{size};
      style.h_align = HAlign::kCenter;
      TextBlock block = fit_text_block(g.name, style, slot - kSlotGap, kNameLines, size);
      if (block.elided) break;
      names.push_back(std::move(block));
    }
    if (names.size() == f.groups.size()) return names;
  }
  return std::nullopt;
}

// Names upright, one line each, as large as the slot allows, elided beyond kUprightLength or 0.3
// of the page's height.
std::vector<TextBlock> names_upright(const StripFigure& f, double slot, double height_pt) {
  std::vector<TextBlock> names;
  for (const StripGroup& g : f.groups) {
    TextStyle style{std::min(kUprightFont, (slot - kSlotGap) / kLineSpacing)};
    style.h_align = HAlign::kRight;
    style.v_align = VAlign::kCenter;
    style.angle_deg = 90;
    names.push_back(
        {style, {elide_middle(g.name, style, std::min(kUprightLength, 0.3 * height_pt))}});
  }
  return names;
}

Strip lay_out(const StripFigure& f, Canvas& canvas, const std::filesystem::path& out) {
  Strip s{Axes(canvas), {}, {}, {}, {}};
  StripFigureLayout& l = s.layout;
  l.width_pt = canvas.width_pt();
  l.height_pt = canvas.height_pt();
  Axes& a = s.axes;
  const auto [lo, hi] = y_range(f);
  a.set_y_limits(lo, hi);
  a.set_title(f.title);
  a.set_legend(LegendPlace::kNone);
  a.set_x_tick_labels(false);
  std::vector<std::string> categories;
  for (const StripGroup& g : f.groups) categories.push_back(g.name);
  a.add_grouped_bars(categories, {});  // categories at 0, 1, ... without bars: their ticks

  const double count_band = kCountGap + measure_text("0", {kCountFont}).height();
  const double y_label_room =
      f.y_label.empty() ? 0 : measure_text("0", {kYLabelFont}).height() + kYLabelPad;
  Margins least{0, 0, a.required_margins().top + count_band, 0};
  // The names' height sets the bottom margin, which can change the y ticks and so the left margin
  // (the y label left of the tick labels) and the slots the names were set in: settle, the bottom
  // margin only growing, until the names fit it. Names still changing after a few passes stand
  // upright, which need the same room in any slot.
  for (int pass = 0;; ++pass) {
    least.left = a.required_margins().left + y_label_room;
    a.set_min_margins(least);
    l.plot = a.plot_area();
    const double slot = l.plot.width / static_cast<double>(f.groups.size());
    if (slot < kMinSlot)
      throw_file_error(out, format("%.2f in leaves %.0f pt a group for %zu groups; %.0f pt at "
                                   "least: widen the figure",
                                   l.width_pt / kPointsPerInch, slot, f.groups.size(), kMinSlot));
    auto across = pass >= 6 ? std::nullopt : names_across(f, slot);
    l.upright_names = !across;
    s.names = across ? std::move(*across) : names_upright(f, slot, l.height_pt);
    double names_h = 0;
    for (const TextBlock& b : s.names)
      names_h = std::max(names_h, l.upright_names ? b.width() : b.height());
    const double bottom = kNameTop + names_h + kOuterPad;
    const bool left_settled =
        std::abs(a.required_margins().left + y_label_room - least.left) < 0.01;
    if (bottom <= least.bottom + 0.01 && left_settled) break;
    least.bottom = std::max(least.bottom, bottom);
  }
  if (l.plot.height < 2 * kPointRadius + 10)
    throw_file_error(out, format("%.2f in is too short for the plot under its labels",
                                 l.height_pt / kPointsPerInch));

  const double slot = l.plot.width / static_cast<double>(f.groups.size());
  l.y_lo = lo;
  l.y_hi = hi;
  l.box_half_width = kBoxHalf * std::min(slot, kMaxBoxHalf / kBoxHalf);
  if (!f.y_label.empty()) {
    TextStyle style{kYLabelFont};
    style.h_align = HAlign::kCenter;
    style.v_align = VAlign::kTop;
    style.angle_deg = 90;
    s.y_label = fit_text_block(f.y_label, style, l.plot.height, 1, kMinYLabelFont);
    const double length = s.y_label.width(), thick = measure_text("0", s.y_label.style).height();
    l.y_label = {kOuterPad, l.plot.y + (l.plot.height - length) / 2, thick, length};
  }
  const double names_top = l.plot.y + l.plot.height + kNameTop;
  for (std::size_t i = 0; i < f.groups.size(); ++i) {
    const double x = a.x_to_pt(static_cast<double>(i));
    l.group_x.push_back(x);
    const TextBlock& name = s.names[i];
    if (l.upright_names) {
      const double thick = measure_text("0", name.style).height();
      l.names.push_back({x - thick / 2, names_top, thick, name.width()});
    } else {
      l.names.push_back({x - name.width() / 2, names_top, name.width(), name.height()});
    }
    TextStyle count{kCountFont, false, kCountInk, HAlign::kCenter, VAlign::kBottom};
    s.counts.push_back(fit_text_block("n = " + std::to_string(f.groups[i].values.size()), count,
                                      slot - kSlotGap, 1, kMinCountFont));
    const TextBlock& c = s.counts.back();
    const double h = measure_text("0", c.style).height();
    l.counts.push_back({x - c.width() / 2, l.plot.y - kCountGap - h, c.width(), h});
  }
  return s;
}

void draw_group(Canvas& canvas, const Axes& a, const StripGroup& g, double x, double half,
                const StripFigure& f, const Colormap& map) {
  if (g.values.empty()) return;
  cairo_t* cr = canvas.cr();
  const BoxStats b = box_stats(g.values);
  const double top = a.y_to_pt(b.q3), bottom = a.y_to_pt(b.q1);
  // Whiskers with caps, the box over them, the median across it.
  for (const auto& [from, to] : {std::pair{b.q3, b.whisker_high}, std::pair{b.q1, b.whisker_low}}) {
    if (from == to) continue;
    canvas.stroke_line(x, a.y_to_pt(from), x, a.y_to_pt(to), kBoxInk, 0.8);
    canvas.stroke_line(x - half / 2, a.y_to_pt(to), x + half / 2, a.y_to_pt(to), kBoxInk, 0.8);
  }
  if (bottom - top > 0.01) {
    cairo_save(cr);
    cairo_rectangle(cr, x - half, top, 2 * half, bottom - top);
    set_source(cr, kBoxFill);
    cairo_fill_preserve(cr);
    set_source(cr, kBoxInk);
    cairo_set_line_width(cr, 0.8);
    cairo_stroke(cr);
    cairo_restore(cr);
  }
  const double median = a.y_to_pt(b.median);
  canvas.stroke_line(x - half, median, x + half, median, kMedian, 1.6);
  // The points over the box, in the order given.
  cairo_save(cr);
  cairo_set_line_width(cr, 0.5);
  for (std::size_t i = 0; i < g.values.size(); ++i) {
    const double v = g.values[i];
    cairo_new_sub_path(cr);
    cairo_arc(cr, x + jitter(i) * half, a.y_to_pt(v), kPointRadius, 0, 2 * std::numbers::pi);
    set_source(cr, map.at((v - f.y_min) / (f.y_max - f.y_min)));
    cairo_fill_preserve(cr);
    set_source(cr, kPointEdge);
    cairo_stroke(cr);
  }
  cairo_restore(cr);
}

// The layout at a page width: measured on a canvas of one pixel an inch, never saved.
StripFigureLayout measure(const StripFigure& f, double width_in, const std::filesystem::path& out) {
  Canvas measuring(out, width_in, f.height_in, 1.0);
  return lay_out(f, measuring, out).layout;
}

// width_in, or where it is 0: kGroupIn a group and kAxisIn, kLeastIn at least; more a group (to
// kMostGroupIn, the page to kMostAutoIn) where that keeps the names across the axis.
double page_width_in(const StripFigure& f, const std::filesystem::path& out) {
  if (f.width_in > 0) return f.width_in;
  const double n = static_cast<double>(f.groups.size());
  const auto width = [&](double group_in) { return std::max(kLeastIn, kAxisIn + n * group_in); };
  for (double group_in = kGroupIn; group_in <= kMostGroupIn + 1e-9; group_in += 0.05) {
    if (width(group_in) > kMostAutoIn) break;
    if (!measure(f, width(group_in), out).upright_names) return width(group_in);
  }
  return width(kGroupIn);
}

}  // namespace

StripFigureLayout strip_figure_layout(const StripFigure& f, const std::filesystem::path& out) {
  validate(f, out);
  return measure(f, page_width_in(f, out), out);
}

void write_strip_figure(const StripFigure& f, const std::filesystem::path& out) {
  validate(f, out);
  const Colormap map = named_colormap(f.colormap, out);
  Canvas canvas(out, page_width_in(f, out), f.height_in, f.dpi);
  const Strip s = lay_out(f, canvas, out);
  const StripFigureLayout& l = s.layout;
  s.axes.draw();
  if (!f.y_label.empty())
    canvas.draw_text(l.y_label.x, l.y_label.y + l.y_label.height / 2, s.y_label.lines.front(),
                     s.y_label.style);
  for (std::size_t i = 0; i < f.groups.size(); ++i) {
    const double x = l.group_x[i];
    draw_group(canvas, s.axes, f.groups[i], x, l.box_half_width, f, map);
    const Rect& name = l.names[i];
    if (l.upright_names)
      canvas.draw_text(x, name.y, s.names[i].lines.front(), s.names[i].style);
    else
      draw_text_block(canvas, x, name.y, s.names[i]);
    canvas.draw_text(x, l.counts[i].y + l.counts[i].height, s.counts[i].lines.front(),
                     s.counts[i].style);
  }
  canvas.save();
}

}  // namespace graspscope::overlays
