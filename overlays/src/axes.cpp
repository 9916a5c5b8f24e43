#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "cairo_image.hpp"
#include "chart.hpp"
#include "graspscope/core/error.hpp"
#include "text_block.hpp"

namespace graspscope::overlays {
namespace {

// Sizes in points, after matplotlib's defaults where it has one.
constexpr double kTickFont = 10, kLabelFont = 11, kTitleFont = 12, kLegendFont = 9.5;
constexpr double kLineLabelFont = 9, kLetterFont = 13;
constexpr double kTickLength = 3.5, kMinorTickLength = 2, kTickPad = 3.5, kLabelPad = 4;
constexpr double kOuterPad = 5, kTitlePad = 6, kSpineWidth = 0.8;
constexpr double kLegendInset = 6, kLegendPad = 5, kSwatchWidth = 16, kSwatchGap = 5;
constexpr double kSlantDeg = 30;
constexpr double kArrowLength = 14, kArrowHead = 4.5, kArrowGap = 2;  // points
constexpr Rgb kInk{0, 0, 0}, kGrid{229, 229, 229}, kLegendBorder{204, 204, 204};

double log10_safe(double v) {
  return v > 0 ? std::log10(v) : -std::numeric_limits<double>::infinity();
}

double overlap(const Rect& a, const Rect& b) {
  const double w = std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x);
  const double h = std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y);
  return w > 0 && h > 0 ? w * h : 0.0;
}

bool intersects(const Rect& a, const Rect& b) { return overlap(a, b) > 0; }

void check_limits(double lo, double hi, Scale scale, const char* axis) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi) ||
      (scale == Scale::kLog10 && !(lo > 0))) {
    std::ostringstream text;
    text << axis << " limits [" << lo << ", " << hi << "] must be finite, ascending"
         << (scale == Scale::kLog10 ? " and positive on a log axis" : "");
    throw Error(text.str());
  }
}

std::pair<double, double> pad_range(double lo, double hi, Scale scale, double share) {
  if (scale == Scale::kLog10) {
    double a = std::log10(lo), b = std::log10(hi);
    if (b - a < 1e-9) a -= 0.5, b += 0.5;
    const double pad = (b - a) * share;
    return {std::pow(10.0, a - pad), std::pow(10.0, b + pad)};
  }
  if (hi - lo <= std::abs(hi) * 1e-12) {
    const double half = lo == 0 ? 0.5 : std::abs(lo) * 0.1;
    return {lo - half, hi + half};
  }
  const double pad = (hi - lo) * share;
  return {lo - pad, hi + pad};
}

}  // namespace

struct Axes::Layout {
  std::pair<double, double> x, y;
  std::vector<Tick> x_ticks, y_ticks;
  bool slanted = false;  // category labels at kSlantDeg
  Rect legend;           // empty without a legend
  Margins natural;       // what the content needs (the margins only grow while settling)
  Margins margins;       // used: natural, or the minimum margins where larger
  Rect plot;

  double map_x(double v, Scale scale) const {
    const double t = scale == Scale::kLog10 ? (log10_safe(v) - std::log10(x.first)) /
                                                  (std::log10(x.second) - std::log10(x.first))
                                            : (v - x.first) / (x.second - x.first);
    return plot.x + t * plot.width;
  }
  // Where bars rise from: 0, or the bottom of a log axis.
  double baseline(Scale scale) const {
    return scale == Scale::kLog10 ? y.first : std::max(y.first, 0.0);
  }
  double map_y(double v, Scale scale) const {
    const double t = scale == Scale::kLog10 ? (log10_safe(v) - std::log10(y.first)) /
                                                  (std::log10(y.second) - std::log10(y.first))
                                            : (v - y.first) / (y.second - y.first);
    return plot.y + plot.height * (1 - t);
  }
};

Axes::Axes(Canvas& canvas) : Axes(canvas, Rect{0, 0, canvas.width_pt(), canvas.height_pt()}) {}

Axes::Axes(Canvas& canvas, Rect frame) : canvas_(&canvas), frame_(frame) {}

void Axes::set_x_limits(double lo, double hi) {
  check_limits(lo, hi, x_scale_, "x");
  x_fixed_ = true;
  x_limits_ = {lo, hi};
}

void Axes::set_y_limits(double lo, double hi) {
  check_limits(lo, hi, y_scale_, "y");
  y_fixed_ = true;
  y_limits_ = {lo, hi};
}

void Axes::add_bars(Bars bars) {
  GS_CHECK(bars.edges.size() == bars.heights.size() + 1, "bars need one more edge than heights");
  GS_CHECK(std::is_sorted(bars.edges.begin(), bars.edges.end()), "bar edges must ascend");
  if (!bars.legend.empty()) legend_.push_back({LegendEntry::kSwatch, bars.legend, bars.color});
  bars_.push_back(std::move(bars));
}

void Axes::add_vline(VLine line) {
  if (!line.legend.empty())
    legend_.push_back({LegendEntry::kLine, line.legend, line.color, line.style, line.width_pt});
  vlines_.push_back(std::move(line));
}

void Axes::add_grouped_bars(std::vector<std::string> categories, std::vector<BarSeries> series) {
  for (const BarSeries& s : series) {
    GS_CHECK(s.values.size() == categories.size(), "one bar value per category");
    if (!s.name.empty()) legend_.push_back({LegendEntry::kSwatch, s.name, s.color});
  }
  categories_ = std::move(categories);
  series_ = std::move(series);
}

void Axes::add_curve(Curve curve) {
  GS_CHECK(curve.x.size() == curve.y.size(), "a curve needs one y per x");
  if (!curve.legend.empty())
    legend_.push_back({LegendEntry::kLine, curve.legend, curve.color, curve.style, curve.width_pt});
  curves_.push_back(std::move(curve));
}

void Axes::add_legend_text(std::string text) {
  legend_.push_back({LegendEntry::kText, std::move(text), kInk});
}

std::pair<double, double> Axes::content_x() const {
  if (x_fixed_) return x_limits_;
  if (!categories_.empty()) return {-0.5, categories_.size() - 0.5};
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const auto take = [&](double v) {
    if (std::isfinite(v) && (x_scale_ == Scale::kLinear || v > 0)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  };
  for (const Bars& b : bars_) {
    for (double e : b.edges) take(e);
  }
  for (const VLine& l : vlines_) take(l.x);
  for (const Curve& c : curves_)
    for (double x : c.x) take(x);
  if (!std::isfinite(lo))
    return x_scale_ == Scale::kLog10 ? std::pair{1.0, 10.0} : std::pair{0.0, 1.0};
  return pad_range(lo, hi, x_scale_, 0.02);
}

std::pair<double, double> Axes::content_y() const {
  if (y_fixed_) return y_limits_;
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  const auto take = [&](double v) {
    if (std::isfinite(v)) {
      hi = std::max(hi, v);
      if (v > 0) lo = std::min(lo, v);
    }
  };
  for (const Bars& b : bars_) {
    for (double h : b.heights) take(h);
  }
  for (const BarSeries& s : series_) {
    for (double v : s.values) take(v);
  }
  for (const Curve& c : curves_)
    for (double v : c.y) take(v);
  const bool line_labels =
      std::any_of(vlines_.begin(), vlines_.end(), [](const VLine& l) { return !l.label.empty(); });
  if (y_scale_ == Scale::kLog10) {
    if (!std::isfinite(lo)) return {1.0, 10.0};
    // Headroom in decades for the line labels and the legend above the tallest bar.
    const double top = std::log10(hi) + (line_labels ? 0.45 : 0.2);
    const double bottom = std::floor(std::log10(lo / 2));  // the smallest bar stays visible
    return {std::pow(10.0, bottom), std::pow(10.0, std::max(top, bottom + 1))};
  }
  if (hi <= 0) return {0.0, 1.0};
  return {0.0, hi * (line_labels ? 1.16 : 1.06)};
}

Axes::Layout Axes::layout() const {
  Layout l;
  l.x = content_x();
  l.y = content_y();
  const TextStyle tick_style{.size_pt = font(kTickFont)};
  const double tick_height = measure_text("0", tick_style).height();
  const auto width_of = [&](const std::string& s) { return measure_text(s, tick_style).width; };

  Margins m{kOuterPad, kOuterPad, kOuterPad, kOuterPad};
  for (int pass = 0; pass < 6; ++pass) {
    const Margins used{std::max(m.left, min_margins_.left), std::max(m.right, min_margins_.right),
                       std::max(m.top, min_margins_.top), std::max(m.bottom, min_margins_.bottom)};
    l.margins = used;
    l.plot = Rect{frame_.x + used.left, frame_.y + used.top,
                  std::max(frame_.width - used.left - used.right, 1.0),
                  std::max(frame_.height - used.top - used.bottom, 1.0)};

    // The legend may need headroom above the data, which changes the y ticks.
    const std::pair<double, double> previous_y = l.y;
    l.y = content_y();
    make_arrow_room(l);
    place_legend(l);

    // y ticks: about one per 22 pt of height.
    const int y_max = std::clamp(static_cast<int>(l.plot.height / 22), 2, 9);
    l.y_ticks = y_scale_ == Scale::kLog10
                    ? log_ticks(l.y.first, l.y.second, y_max)
                    : linear_ticks(l.y.first, l.y.second, y_max, y_integer_ ? 1.0 : 0.0);

    // x ticks: as many as fit with their labels apart.
    l.slanted = false;
    if (!categories_.empty()) {
      l.x_ticks.clear();
      double widest = 0;
      for (std::size_t k = 0; k < categories_.size(); ++k) {
        l.x_ticks.push_back({static_cast<double>(k), categories_[k]});
        widest = std::max(widest, width_of(categories_[k]));
      }
      l.slanted = x_tick_labels_ && widest + 6 > l.plot.width / categories_.size();
    } else {
      for (int x_max = 10; x_max >= 2; --x_max) {
        l.x_ticks = x_scale_ == Scale::kLog10 ? log_ticks(l.x.first, l.x.second, x_max)
                                              : linear_ticks(l.x.first, l.x.second, x_max);
        double previous_x = -1e300, previous_half = 0;
        bool fits = true;
        for (const Tick& t : l.x_ticks) {
          if (t.label.empty()) continue;
          const double x = l.map_x(t.value, x_scale_), half = width_of(t.label) / 2;
          if (x - previous_x < previous_half + half + 8) fits = false;
          previous_x = x;
          previous_half = half;
        }
        if (fits) break;
      }
    }

    // The margins these ticks need.
    Margins need;
    need.left = kOuterPad + kTickLength + kTickPad;
    double widest_y = 0;
    for (const Tick& t : l.y_ticks) widest_y = std::max(widest_y, width_of(t.label));
    need.left += widest_y;
    if (!y_label_.empty())
      need.left += kLabelPad + measure_text(y_label_, {.size_pt = font(kLabelFont)}).height();
    need.bottom = kOuterPad + kTickLength;
    const double sin_a = std::sin(kSlantDeg * std::numbers::pi / 180);
    const double cos_a = std::cos(kSlantDeg * std::numbers::pi / 180);
    need.right = kOuterPad;
    if (x_tick_labels_) {
      double label_height = tick_height;
      for (const Tick& t : l.x_ticks) {
        if (t.label.empty()) continue;
        const double w = width_of(t.label), x = l.map_x(t.value, x_scale_);
        if (l.slanted) {
          label_height = std::max(label_height, w * sin_a + tick_height * cos_a);
          need.left = std::max(need.left, kOuterPad + w * cos_a - (x - l.plot.x));
        } else {
          need.left = std::max(need.left, kOuterPad + w / 2 - (x - l.plot.x));
          need.right = std::max(need.right, kOuterPad + w / 2 - (l.plot.x + l.plot.width - x));
        }
      }
      need.bottom += kTickPad + label_height;
    }
    if (!x_label_.empty())
      need.bottom += kLabelPad + measure_text(x_label_, {.size_pt = font(kLabelFont)}).height();
    need.top = kOuterPad + tick_height / 2;  // the top y tick label reaches above the plot
    double header = 0;
    if (!title_.empty()) {
      const std::size_t lines = title_lines(l).size();
      header = (lines - 1) * kLineSpacing * font(kTitleFont) +
               measure_text(title_, {.size_pt = font(kTitleFont)}).height();
    }
    if (!letter_.empty())
      header = std::max(
          header, measure_text(letter_, {.size_pt = font(kLetterFont), .bold = true}).height());
    if (header > 0) need.top = std::max(need.top, kOuterPad + header + kTitlePad);
    const bool same = std::abs(need.left - m.left) < 0.01 &&
                      std::abs(need.right - m.right) < 0.01 && std::abs(need.top - m.top) < 0.01 &&
                      std::abs(need.bottom - m.bottom) < 0.01;
    // Never shrink: the ticks just chosen must keep the room they were chosen with.
    m = Margins{std::max(need.left, pass == 0 ? need.left : m.left),
                std::max(need.right, pass == 0 ? need.right : m.right),
                std::max(need.top, pass == 0 ? need.top : m.top),
                std::max(need.bottom, pass == 0 ? need.bottom : m.bottom)};
    if (same && pass > 0 && l.y == previous_y) break;
  }
  l.natural = m;
  return l;
}

// How far the panel letter reaches into the plot's width from its left, points (0: not at all).
double Axes::letter_clearance(const Layout& l) const {
  if (letter_.empty()) return 0;
  const double right =
      frame_.x + kOuterPad + 4 +
      measure_text("(" + letter_ + ")", {.size_pt = font(kLetterFont), .bold = true}).width;
  return std::max(0.0, right - l.plot.x);
}

// The title in lines as wide as the plot, less the letter's clearance on both sides.
std::vector<std::string> Axes::title_lines(const Layout& l) const {
  if (title_.empty()) return {};
  return wrap_text(title_, {.size_pt = font(kTitleFont)}, l.plot.width - 2 * letter_clearance(l));
}

Margins Axes::required_margins() const { return layout().natural; }
Rect Axes::plot_area() const { return layout().plot; }
std::pair<double, double> Axes::x_limits() const { return layout().x; }
std::pair<double, double> Axes::y_limits() const { return layout().y; }
std::vector<Tick> Axes::x_ticks() const { return layout().x_ticks; }
std::vector<Tick> Axes::y_ticks() const { return layout().y_ticks; }
double Axes::x_to_pt(double x) const { return layout().map_x(x, x_scale_); }
double Axes::y_to_pt(double y) const { return layout().map_y(y, y_scale_); }

double Axes::bar_top_at(double x) const {
  double top = 0;
  for (const Bars& b : bars_) {
    for (std::size_t i = 0; i < b.heights.size(); ++i)
      if (b.edges[i] <= x && x <= b.edges[i + 1] && std::isfinite(b.heights[i]))
        top = std::max(top, b.heights[i]);
  }
  return top;
}

// The y range grows (unless fixed) so that an arrow's label, an arrow of kArrowLength and a gap
// fit above the bars under it.
void Axes::make_arrow_room(Layout& l) const {
  if (y_fixed_) return;
  const Rect& p = l.plot;
  for (const auto& [index, box] : line_label_boxes(l)) {
    const VLine& v = vlines_[index];
    if (!v.arrow) continue;
    const double bar = bar_top_at(v.x);
    if (y_scale_ == Scale::kLog10 && !(bar > 0)) continue;
    // The share of the plot height, from the bottom, that the bar may reach.
    const double free =
        (p.y + p.height - (box.y + box.height + kArrowLength + 2 * kArrowGap)) / p.height;
    if (free < 0.1) continue;  // no room at this height: the arrow is as long as it can be
    if (y_scale_ == Scale::kLog10) {
      const double a = std::log10(l.y.first), t = (std::log10(bar) - a) / free;
      l.y.second = std::max(l.y.second, std::pow(10.0, a + t));
    } else {
      l.y.second = std::max(l.y.second, l.y.first + (bar - l.y.first) / free);
    }
  }
}

std::vector<Rect> Axes::data_rects(const Layout& l) const {
  const Rect& p = l.plot;
  const double bottom = p.y + p.height;
  const double baseline = l.baseline(y_scale_);
  const double base_pt = std::min(l.map_y(baseline, y_scale_), bottom);
  const auto top_of = [&](double v) {
    if (y_scale_ == Scale::kLog10 && !(v > 0)) return base_pt;
    return std::clamp(l.map_y(v, y_scale_), p.y, base_pt);
  };
  std::vector<Rect> rects;
  for (const Bars& b : bars_) {
    for (std::size_t i = 0; i < b.heights.size(); ++i) {
      const double x0 = l.map_x(b.edges[i], x_scale_), x1 = l.map_x(b.edges[i + 1], x_scale_);
      const double top = top_of(b.heights[i]);
      if (top < base_pt) rects.push_back({x0, top, x1 - x0, base_pt - top});
    }
  }
  const double group = 0.8, width = series_.empty() ? 0 : group / series_.size();
  for (std::size_t s = 0; s < series_.size(); ++s) {
    for (std::size_t k = 0; k < categories_.size(); ++k) {
      const double x0 = l.map_x(k - group / 2 + s * width, x_scale_);
      const double x1 = l.map_x(k - group / 2 + (s + 1) * width, x_scale_);
      const double top = top_of(series_[s].values[k]);
      if (top < base_pt) rects.push_back({x0, top, x1 - x0, base_pt - top});
    }
  }
  for (const VLine& v : vlines_) {
    if (x_scale_ == Scale::kLog10 && !(v.x > 0)) continue;
    const double x = l.map_x(v.x, x_scale_);
    rects.push_back({x - v.width_pt / 2 - 1, p.y, v.width_pt + 2, p.height});
  }
  return rects;
}

// Labels at the top of the lines, beside them (left of a line near the right end), moved down
// where they would meet another.
std::vector<std::pair<std::size_t, Rect>> Axes::line_label_boxes(const Layout& l) const {
  const Rect& p = l.plot;
  const double right = p.x + p.width;
  std::vector<std::pair<std::size_t, Rect>> boxes;
  for (std::size_t i = 0; i < vlines_.size(); ++i) {
    const VLine& v = vlines_[i];
    if (v.label.empty() || (x_scale_ == Scale::kLog10 && !(v.x > 0))) continue;
    const double x = l.map_x(v.x, x_scale_);
    if (x < p.x || x > right) continue;
    const TextSize size = measure_text(v.label, {.size_pt = font(kLineLabelFont)});
    const bool on_right = x + 3 + size.width <= right - 2;
    Rect box{on_right ? x + 3 : x - 3 - size.width, p.y + 3, size.width, size.height()};
    if (v.arrow)  // centred over the arrow, kept inside the plot
      box.x = std::clamp(x - size.width / 2, p.x + 2, std::max(p.x + 2, right - 2 - size.width));
    while (std::any_of(boxes.begin(), boxes.end(),
                       [&](const auto& other) { return intersects(box, other.second); }))
      box.y += size.height() + 2;
    boxes.push_back({i, box});
  }
  return boxes;
}

// The legend goes in the first corner (upper right, upper left, lower left, lower right) that
// crosses the fewest lines and line labels and, among those, needs the least headroom above the
// data to cover none of it; the y limit grows by that headroom unless it was fixed. Where no
// corner can be kept clear, the one covering the least data area.
std::pair<double, double> Axes::legend_size() const {
  if (legend_.empty() || legend_place_ == LegendPlace::kNone) return {0, 0};
  const TextStyle text_style{.size_pt = font(kLegendFont)};
  const double row = measure_text("0", text_style).height() * 1.25;
  const bool swatches = std::any_of(legend_.begin(), legend_.end(), [](const LegendEntry& e) {
    return e.kind != LegendEntry::kText;
  });
  double widest = 0;
  for (const LegendEntry& e : legend_)
    widest = std::max(widest, measure_text(e.text, text_style).width);
  return {2 * kLegendPad + (swatches ? kSwatchWidth + kSwatchGap : 0) + widest,
          2 * kLegendPad + row * legend_.size()};
}

std::pair<double, double> Axes::min_plot_size() const {
  const Layout l = layout();
  const auto [legend_w, legend_h] = legend_size();
  double width = std::max(60.0, legend_w > 0 ? legend_w + 2 * kLegendInset : 0.0);
  // A corner legend leaves 30 % of the plot under it for the bars (place_legend).
  double height = std::max(24.0, legend_h > 0 ? (legend_h + kLegendInset + 3) / 0.7 : 0.0);
  const TextStyle line_style{.size_pt = font(kLineLabelFont)};
  for (const VLine& v : vlines_) {
    if (v.label.empty()) continue;
    const TextSize size = measure_text(v.label, line_style);
    width = std::max(width, size.width + 6);
    if (v.arrow) height = std::max(height, size.height() + kArrowLength + 2 * kArrowGap + 20);
  }
  if (!title_.empty()) {
    // The title, wrapped, is centred over the plot, clear of the panel letter at the frame's left.
    const TextStyle title_style{.size_pt = font(kTitleFont)};
    double widest = 0;  // of its pieces that no line can break
    for (const std::string& piece : wrap_text(title_, title_style, 0))
      widest = std::max(widest, measure_text(piece, title_style).width);
    width = std::max(width, widest + 2 * letter_clearance(l));
  }
  return {width, height};
}

void Axes::place_legend(Layout& l) const {
  l.legend = Rect{};
  const auto [w, h] = legend_size();
  if (w <= 0) return;
  const Rect& p = l.plot;
  const double right = p.x + p.width, bottom = p.y + p.height;
  std::array<Rect, 4> corners{{{right - kLegendInset - w, p.y + kLegendInset, w, h},
                               {p.x + kLegendInset, p.y + kLegendInset, w, h},
                               {p.x + kLegendInset, bottom - kLegendInset - h, w, h},
                               {right - kLegendInset - w, bottom - kLegendInset - h, w, h}}};
  std::vector<std::size_t> candidates;
  switch (legend_place_) {
    case LegendPlace::kUpperRight:
      candidates = {0};
      break;
    case LegendPlace::kUpperLeft:
      candidates = {1};
      break;
    case LegendPlace::kLowerLeft:
      candidates = {2};
      break;
    case LegendPlace::kLowerRight:
      candidates = {3};
      break;
    default:
      candidates = {0, 1, 2, 3};
  }

  const double baseline = l.baseline(y_scale_);
  const auto to_t = [&](double v) {  // data -> share of the y range
    return y_scale_ == Scale::kLog10 ? (std::log10(v) - std::log10(l.y.first)) /
                                           (std::log10(l.y.second) - std::log10(l.y.first))
                                     : (v - l.y.first) / (l.y.second - l.y.first);
  };
  const auto from_t = [&](double t) {  // share of the current range -> data
    return y_scale_ == Scale::kLog10
               ? std::pow(10.0, std::log10(l.y.first) +
                                    t * (std::log10(l.y.second) - std::log10(l.y.first)))
               : l.y.first + t * (l.y.second - l.y.first);
  };
  const std::vector<Rect> data = data_rects(l);
  const auto labels = line_label_boxes(l);
  struct Choice {
    std::size_t corner = 0;
    int crossings = 0;
    double headroom = 0;  // share of the current y range to add on top
  };
  std::vector<Choice> feasible;
  for (std::size_t c : candidates) {
    Rect& box = corners[c];
    // An upper corner goes down below the line labels it would cover.
    for (const auto& label : labels)
      if (c < 2 && intersects(box, label.second))
        box.y = std::max(box.y, label.second.y + label.second.height + 3);
    Choice choice{c, 0, 0};
    for (const VLine& v : vlines_) {
      if (x_scale_ == Scale::kLog10 && !(v.x > 0)) continue;
      const double x = l.map_x(v.x, x_scale_);
      choice.crossings += x > box.x - 2 && x < box.x + box.width + 2;
    }
    for (const auto& label : labels) choice.crossings += intersects(box, label.second);
    // The tallest bar under the box's columns.
    double tallest = baseline;
    const auto take = [&](double x0, double x1, double value) {
      if (x1 > box.x - 2 && x0 < box.x + box.width + 2 && std::isfinite(value) &&
          (y_scale_ == Scale::kLinear || value > 0))
        tallest = std::max(tallest, value);
    };
    for (const Bars& b : bars_) {
      for (std::size_t i = 0; i < b.heights.size(); ++i)
        take(l.map_x(b.edges[i], x_scale_), l.map_x(b.edges[i + 1], x_scale_), b.heights[i]);
    }
    const double group = 0.8, width = series_.empty() ? 0 : group / series_.size();
    for (std::size_t s = 0; s < series_.size(); ++s) {
      for (std::size_t k = 0; k < categories_.size(); ++k)
        take(l.map_x(k - group / 2 + s * width, x_scale_),
             l.map_x(k - group / 2 + (s + 1) * width, x_scale_), series_[s].values[k]);
    }
    for (const Curve& curve : curves_)
      for (std::size_t i = 0; i < curve.x.size(); ++i) {
        const double x = l.map_x(curve.x[i], x_scale_);
        take(x - 3, x + 3, curve.y[i]);  // a point, and its marker
      }
    if (tallest > baseline) {
      if (c >= 2) continue;  // a lower corner over bars: the bars rise from under it
      // The box's bottom as a share of the plot height, from the bottom up; the data must stay
      // under it: to_t(tallest) * range / (range + headroom) <= free.
      const double free = (bottom - (box.y + box.height + 3)) / p.height;
      if (free < 0.3) continue;
      const double need = std::max(0.0, to_t(tallest) / free - 1.0);
      if (need > 0 && y_fixed_) continue;
      choice.headroom = need;
    }
    feasible.push_back(choice);
  }
  if (!feasible.empty()) {
    Choice best = feasible.front();
    for (const Choice& c : feasible) {
      if (c.crossings < best.crossings ||
          (c.crossings == best.crossings && c.headroom < best.headroom - 0.01))
        best = c;
    }
    l.legend = corners[best.corner];
    if (best.headroom > 0) l.y.second = from_t(1.0 + best.headroom);
    return;
  }
  // No corner stays clear: the one covering the least.
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t c : candidates) {
    double covered = 0;
    for (const Rect& r : data) covered += overlap(corners[c], r);
    for (const auto& label : labels) covered += overlap(corners[c], label.second);
    if (covered < least - 1e-6 * w * h) {
      least = covered;
      l.legend = corners[c];
    }
  }
}

void Axes::draw() const {
  const Layout l = layout();
  cairo_t* cr = canvas_->cr();
  cairo_save(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  if (y_grid_) draw_grid(l);
  draw_data(l);
  draw_line_labels(l);
  draw_spines_and_ticks(l);
  draw_labels(l);
  if (l.legend.width > 0) draw_legend(l);
  canvas_->mark(BoxKind::kPanel, l.plot, title_.empty() ? y_label_ : title_);
  cairo_restore(cr);
}

// Light lines under the data, at the labelled y ticks.
void Axes::draw_grid(const Layout& l) const {
  cairo_t* cr = canvas_->cr();
  const Rect& p = l.plot;
  set_source(cr, kGrid);
  cairo_set_line_width(cr, kSpineWidth);
  for (const Tick& t : l.y_ticks) {
    if (t.label.empty()) continue;
    const double y = l.map_y(t.value, y_scale_);
    if (y < p.y - 0.01 || y > p.y + p.height + 0.01) continue;
    cairo_move_to(cr, p.x, y);
    cairo_line_to(cr, p.x + p.width, y);
  }
  cairo_stroke(cr);
}

// The bars and lines, clipped to the plot area.
void Axes::draw_data(const Layout& l) const {
  cairo_t* cr = canvas_->cr();
  const Rect& p = l.plot;
  const double bottom = p.y + p.height;
  const double base_pt = std::min(l.map_y(l.baseline(y_scale_), y_scale_), bottom);
  const auto y_of = [&](double v) {
    if (y_scale_ == Scale::kLog10 && !(v > 0)) return base_pt;
    return l.map_y(v, y_scale_);
  };
  cairo_save(cr);
  cairo_rectangle(cr, p.x, p.y, p.width, p.height);
  cairo_clip(cr);
  for (const Bars& b : bars_) {
    // One outline for all the bins, so that neighbouring bins show no seams.
    set_source(cr, b.color);
    cairo_move_to(cr, l.map_x(b.edges.front(), x_scale_), base_pt);
    for (std::size_t i = 0; i < b.heights.size(); ++i) {
      const double x0 = l.map_x(b.edges[i], x_scale_), x1 = l.map_x(b.edges[i + 1], x_scale_);
      const double top = std::min(y_of(b.heights[i]), base_pt);
      cairo_line_to(cr, x0, top);
      cairo_line_to(cr, x1, top);
    }
    cairo_line_to(cr, l.map_x(b.edges.back(), x_scale_), base_pt);
    cairo_close_path(cr);
    cairo_fill(cr);
  }
  if (!series_.empty()) {
    const double group = 0.8, width = group / series_.size();
    for (std::size_t s = 0; s < series_.size(); ++s) {
      set_source(cr, series_[s].color);
      for (std::size_t k = 0; k < categories_.size(); ++k) {
        const double x0 = l.map_x(k - group / 2 + s * width, x_scale_);
        const double x1 = l.map_x(k - group / 2 + (s + 1) * width, x_scale_);
        const double top = std::min(y_of(series_[s].values[k]), base_pt);
        if (top >= base_pt) continue;
        cairo_rectangle(cr, x0, top, x1 - x0, base_pt - top);
      }
      cairo_fill(cr);
    }
  }
  const auto labels = line_label_boxes(l);
  for (std::size_t i = 0; i < vlines_.size(); ++i) {
    const VLine& v = vlines_[i];
    if (x_scale_ == Scale::kLog10 && !(v.x > 0)) continue;
    const double x = l.map_x(v.x, x_scale_);
    if (!v.arrow) {
      canvas_->stroke_line(x, p.y, x, bottom, v.color, v.width_pt, v.style);
      continue;
    }
    double tail = p.y + kArrowGap;
    for (const auto& [index, box] : labels)
      if (index == i) tail = box.y + box.height + kArrowGap;
    const double tip = std::max(tail + kArrowHead + 2, y_of(bar_top_at(v.x)) - kArrowGap);
    canvas_->stroke_line(x, tail, x, tip - kArrowHead, v.color, v.width_pt);
    set_source(cr, v.color);
    cairo_move_to(cr, x, tip);
    cairo_line_to(cr, x - kArrowHead * 0.55, tip - kArrowHead);
    cairo_line_to(cr, x + kArrowHead * 0.55, tip - kArrowHead);
    cairo_close_path(cr);
    cairo_fill(cr);
  }
  for (const Curve& c : curves_) draw_curve(l, c);
  cairo_restore(cr);
}

// A curve's pieces between NaNs, and its markers.
void Axes::draw_curve(const Layout& l, const Curve& c) const {
  cairo_t* cr = canvas_->cr();
  std::vector<std::pair<double, double>> piece;
  const auto flush = [&] {
    if (c.style != LineStyle::kSolid) {  // the canvas's dashes, a segment at a time
      for (std::size_t i = 1; i < piece.size(); ++i)
        canvas_->stroke_line(piece[i - 1].first, piece[i - 1].second, piece[i].first,
                             piece[i].second, c.color, c.width_pt, c.style);
    } else if (piece.size() > 1) {  // one path, so that its joints are round
      cairo_save(cr);
      cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_set_line_width(cr, c.width_pt);
      set_source(cr, c.color);
      cairo_move_to(cr, piece[0].first, piece[0].second);
      for (std::size_t i = 1; i < piece.size(); ++i)
        cairo_line_to(cr, piece[i].first, piece[i].second);
      cairo_stroke(cr);
      cairo_restore(cr);
    }
    piece.clear();
  };
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    if (!std::isfinite(c.y[i]) || (y_scale_ == Scale::kLog10 && !(c.y[i] > 0))) {
      flush();
      continue;
    }
    piece.push_back({l.map_x(c.x[i], x_scale_), l.map_y(c.y[i], y_scale_)});
    if (c.markers) {
      set_source(cr, c.color);
      cairo_new_sub_path(cr);
      cairo_arc(cr, piece.back().first, piece.back().second, c.width_pt * 1.3, 0,
                2 * std::numbers::pi);
      cairo_fill(cr);
    }
  }
  flush();
}

// Labels at the top of the lines, on a light backing.
void Axes::draw_line_labels(const Layout& l) const {
  cairo_t* cr = canvas_->cr();
  for (const auto& [index, box] : line_label_boxes(l)) {
    const VLine& v = vlines_[index];
    cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
    cairo_rectangle(cr, box.x - 1.5, box.y - 0.5, box.width + 3, box.height + 1);
    cairo_fill(cr);
    canvas_->draw_text(box.x, box.y, v.label,
                       {.size_pt = font(kLineLabelFont),
                        .color = v.color,
                        .v_align = VAlign::kTop,
                        .within = true});
  }
}

// Spines (left and bottom) and ticks, pointing out.
void Axes::draw_spines_and_ticks(const Layout& l) const {
  cairo_t* cr = canvas_->cr();
  const Rect& p = l.plot;
  const double right = p.x + p.width, bottom = p.y + p.height;
  set_source(cr, kInk);
  cairo_set_line_width(cr, kSpineWidth);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
  cairo_move_to(cr, p.x, p.y);
  cairo_line_to(cr, p.x, bottom);
  cairo_line_to(cr, right, bottom);
  cairo_stroke(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  const TextStyle tick_style{.size_pt = font(kTickFont)};
  for (const Tick& t : l.y_ticks) {
    const double y = l.map_y(t.value, y_scale_);
    if (y < p.y - 0.01 || y > bottom + 0.01) continue;
    cairo_move_to(cr, p.x, y);
    cairo_line_to(cr, p.x - (t.label.empty() ? kMinorTickLength : kTickLength), y);
    cairo_stroke(cr);
    if (t.label.empty()) continue;
    TextStyle style = tick_style;
    style.h_align = HAlign::kRight;
    style.v_align = VAlign::kCenter;
    canvas_->draw_text(p.x - kTickLength - kTickPad, y, t.label, style);
  }
  for (const Tick& t : l.x_ticks) {
    const double x = l.map_x(t.value, x_scale_);
    if (x < p.x - 0.01 || x > right + 0.01) continue;
    cairo_move_to(cr, x, bottom);
    cairo_line_to(cr, x, bottom + (t.label.empty() ? kMinorTickLength : kTickLength));
    cairo_stroke(cr);
    if (t.label.empty() || !x_tick_labels_) continue;
    TextStyle style = tick_style;
    style.v_align = VAlign::kTop;
    if (l.slanted) {
      style.h_align = HAlign::kRight;
      style.angle_deg = kSlantDeg;
    } else {
      style.h_align = HAlign::kCenter;
    }
    canvas_->draw_text(x, bottom + kTickLength + kTickPad, t.label, style);
  }
}

// Axis labels, title and panel letter, in the margins the layout left for them.
void Axes::draw_labels(const Layout& l) const {
  const Rect& p = l.plot;
  if (!x_label_.empty()) {
    canvas_->draw_text(
        p.x + p.width / 2, p.y + p.height + l.margins.bottom - kOuterPad, x_label_,
        {.size_pt = font(kLabelFont), .h_align = HAlign::kCenter, .v_align = VAlign::kBottom});
  }
  if (!y_label_.empty()) {
    canvas_->draw_text(p.x - l.margins.left + kOuterPad, p.y + p.height / 2, y_label_,
                       {.size_pt = font(kLabelFont),
                        .h_align = HAlign::kCenter,
                        .v_align = VAlign::kTop,
                        .angle_deg = 90});
  }
  const double header_top = p.y - l.margins.top + kOuterPad;
  const std::vector<std::string> title = title_lines(l);
  for (std::size_t i = 0; i < title.size(); ++i) {
    canvas_->draw_text(
        p.x + p.width / 2, header_top + i * kLineSpacing * font(kTitleFont), title[i],
        {.size_pt = font(kTitleFont), .h_align = HAlign::kCenter, .v_align = VAlign::kTop});
  }
  if (!letter_.empty()) {
    canvas_->draw_text(frame_.x + kOuterPad, header_top, "(" + letter_ + ")",
                       {.size_pt = font(kLetterFont), .bold = true, .v_align = VAlign::kTop});
  }
}

// The legend, where place_legend put it.
void Axes::draw_legend(const Layout& l) const {
  cairo_t* cr = canvas_->cr();
  const TextStyle text_style{
      .size_pt = font(kLegendFont), .v_align = VAlign::kCenter, .within = true};
  const double row = measure_text("0", text_style).height() * 1.25;
  const bool swatches = std::any_of(legend_.begin(), legend_.end(), [](const LegendEntry& e) {
    return e.kind != LegendEntry::kText;
  });
  const double text_x = kLegendPad + (swatches ? kSwatchWidth + kSwatchGap : 0);
  const Rect& box = l.legend;
  canvas_->mark(BoxKind::kLegend, box, "legend");
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, box.x, box.y, box.width, box.height);
  cairo_fill_preserve(cr);
  set_source(cr, kLegendBorder);
  cairo_set_line_width(cr, kSpineWidth);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < legend_.size(); ++i) {
    const LegendEntry& e = legend_[i];
    const double y = box.y + kLegendPad + row * (i + 0.5);
    const double sx = box.x + kLegendPad;
    if (e.kind == LegendEntry::kSwatch) {
      canvas_->fill_rect({sx, y - row * 0.3, kSwatchWidth, row * 0.6}, e.color);
    } else if (e.kind == LegendEntry::kLine) {
      canvas_->stroke_line(sx, y, sx + kSwatchWidth, y, e.color, e.width_pt, e.style);
    }
    canvas_->draw_text(box.x + text_x, y, e.text, text_style);
  }
}

}  // namespace graspscope::overlays
