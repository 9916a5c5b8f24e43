#include "graspscope/overlays/label_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "chart.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"

namespace graspscope::overlays {
namespace {

constexpr Rgb kContextBars{199, 199, 199};  // the histogram behind a method's edges
constexpr double kTopPanelIn = 3.2, kMethodPanelIn = 1.3, kStandaloneIn = 4.8;

std::string format_value(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

std::string plural(std::uint64_t n, const std::string& one, const std::string& many) {
  return format_count(static_cast<std::int64_t>(n)) + " " + (n == 1 ? one : many);
}

void validate(const MetricHistogram& h, const std::filesystem::path& out) {
  if (h.values.empty()) throw_file_error(out, "no metric values to draw");
  for (std::size_t i = 0; i < h.values.size(); ++i) {
    if (!std::isfinite(h.values[i])) {
      std::ostringstream text;
      text << "metric value " << i << " is " << h.values[i] << "; expected finite values";
      throw_file_error(out, text.str());
    }
  }
  if (h.bins < 1) throw_file_error(out, "bins is " + std::to_string(h.bins) + "; expected >= 1");
  if (h.threshold && !std::isfinite(*h.threshold))
    throw_file_error(out, "the threshold is not finite");
  for (const EdgeSet& set : h.edge_sets) {
    const bool finite =
        std::all_of(set.edges.begin(), set.edges.end(), [](double e) { return std::isfinite(e); });
    if (!finite || !std::is_sorted(set.edges.begin(), set.edges.end()))
      throw_file_error(out,
                       "the edges of method \"" + set.method + "\" must be finite and ascending");
  }
}

// The values that a log x axis can place are those > 0.
bool placeable(const MetricHistogram& h, double v) { return !h.log_x || v > 0; }

struct Bins {
  double lo = 0, hi = 0;  // the placeable values' range, widened where it is a point
  std::vector<double> edges, counts;
  std::uint64_t unplaced = 0;  // values a log x axis cannot place
};

// Bins over the placeable values' range.
Bins bins_of(const MetricHistogram& h, const std::filesystem::path& out) {
  Bins b;
  b.lo = std::numeric_limits<double>::infinity();
  b.hi = -b.lo;
  for (double v : h.values) {
    if (!placeable(h, v)) {
      ++b.unplaced;
      continue;
    }
    b.lo = std::min(b.lo, v);
    b.hi = std::max(b.hi, v);
  }
  if (!std::isfinite(b.lo)) throw_file_error(out, "no metric value > 0 to draw on a log x axis");
  if (b.hi <= b.lo) {
    if (h.log_x) {
      b.lo /= 2, b.hi *= 2;
    } else {
      const double half = b.lo == 0 ? 0.5 : std::abs(b.lo) * 0.1;
      b.lo -= half, b.hi += half;
    }
  }
  b.edges = h.log_x ? log_edges(b.lo, b.hi, h.bins) : linear_edges(b.lo, b.hi, h.bins);
  b.counts = histogram_counts(h.values, b.edges);
  return b;
}

// One x range for every panel: the bins, the threshold and every edge that can be placed.
std::pair<double, double> shared_x_limits(const MetricHistogram& h, const Bins& b) {
  double x_lo = b.lo, x_hi = b.hi;
  const auto widen = [&](double v) {
    if (placeable(h, v)) x_lo = std::min(x_lo, v), x_hi = std::max(x_hi, v);
  };
  if (h.threshold) widen(*h.threshold);
  for (const EdgeSet& set : h.edge_sets) {
    for (double e : set.edges) widen(e);
  }
  double pad = 0.02 * (h.log_x ? std::log10(x_hi / x_lo) : x_hi - x_lo);
  return h.log_x ? std::pair{x_lo / std::pow(10.0, pad), x_hi * std::pow(10.0, pad)}
                 : std::pair{x_lo - pad, x_hi + pad};
}

// The histogram and a panel per edge set, sharing the x axis, which only the last one labels.
std::vector<Axes> panels_of(Canvas& canvas, const MetricHistogram& h,
                            std::pair<double, double> x_limits) {
  const std::size_t panels = 1 + h.edge_sets.size();
  std::vector<Axes> axes;
  axes.reserve(panels);
  for (std::size_t i = 0; i < panels; ++i) {
    Axes& a = axes.emplace_back(canvas);
    a.set_x_scale(h.log_x ? Scale::kLog10 : Scale::kLinear);
    if (h.log_y) a.set_y_scale(Scale::kLog10);
    a.set_x_limits(x_limits.first, x_limits.second);
    a.set_y_label("grasps");
    a.set_y_integer(true);
    const bool last = i + 1 == panels;
    a.set_x_tick_labels(last);
    if (last) a.set_x_label(h.units.empty() ? h.metric : h.metric + " (" + h.units + ")");
    if (panels > 1) a.set_panel_letter(std::string(1, static_cast<char>('A' + i % 26)));
  }
  return axes;
}

// The histogram with the threshold (thesis Figure 3.3).
void add_histogram(Axes& top, const MetricHistogram& h, const Bins& b) {
  const std::uint64_t total = h.values.size() + h.collisions;
  top.set_title(h.title.empty() ? h.metric + " of " + plural(total, "grasp", "grasps") : h.title);
  top.add_bars({b.edges, b.counts, tab10(0),
                plural(h.values.size(), "grasp", "grasps") + " not in collision"});
  if (h.threshold && placeable(h, *h.threshold)) {
    const std::string label = "threshold " + format_value(*h.threshold);
    top.add_vline({*h.threshold, Rgb{0, 0, 0}, LineStyle::kDashed, 1.2, label, ""});
  }
  top.add_legend_text(h.collisions == 0 ? std::string("no collisions (metric 0)")
                                        : plural(h.collisions, "collision", "collisions") +
                                              " (metric 0) not shown");
  if (b.unplaced > 0)
    top.add_legend_text(plural(b.unplaced, "value", "values") + " \u2264 0 not shown (log x)");
  if (h.threshold && !placeable(h, *h.threshold))
    top.add_legend_text("threshold " + format_value(*h.threshold) + " not shown (log x)");
}

// Method m's panel (thesis Figure 3.8): its edges over the same histogram.
void add_edge_set(Axes& a, const MetricHistogram& h, std::size_t m, const Bins& b) {
  const EdgeSet& set = h.edge_sets[m];
  a.add_bars({b.edges, b.counts, kContextBars, ""});
  std::size_t hidden = 0;
  bool named = false;  // the first line drawn carries the method's legend entry
  for (double edge : set.edges) {
    if (!placeable(h, edge)) {
      ++hidden;
      continue;
    }
    a.add_vline({edge, tab10(m + 1), LineStyle::kSolid, 1.3, "",
                 named ? "" : set.method + " (" + plural(set.edges.size(), "edge", "edges") + ")"});
    named = true;
  }
  if (!named && !set.edges.empty())
    a.add_legend_text(set.method + " (" + plural(set.edges.size(), "edge", "edges") + ")");
  if (set.edges.empty()) a.add_legend_text(set.method + " (no edges)");
  if (hidden > 0)
    a.add_legend_text(plural(hidden, "edge", "edges") + " \u2264 0 not shown (log x)");
}

}  // namespace

void write_metric_histogram(const MetricHistogram& h, const std::filesystem::path& out) {
  validate(h, out);
  const Bins bins = bins_of(h, out);
  const double height_in =
      h.height_in > 0 ? h.height_in
                      : (h.edge_sets.empty() ? kStandaloneIn
                                             : kTopPanelIn + kMethodPanelIn * h.edge_sets.size());
  Canvas canvas(out, h.width_in, height_in, h.dpi);
  std::vector<Axes> axes = panels_of(canvas, h, shared_x_limits(h, bins));
  add_histogram(axes.front(), h, bins);
  for (std::size_t m = 0; m < h.edge_sets.size(); ++m) add_edge_set(axes[m + 1], h, m, bins);

  std::vector<Axes*> stack;
  for (Axes& a : axes) stack.push_back(&a);
  std::vector<double> weights(axes.size(), 1.0);
  weights[0] = 2;  // the histogram itself
  stack_vertically(stack, Rect{0, 0, canvas.width_pt(), canvas.height_pt()}, 2, weights);
  for (const Axes& a : axes) a.draw();
  canvas.save();
}

std::vector<std::string> class_value_labels(int classes) {
  std::vector<std::string> labels;
  for (int k = 0; k < classes; ++k) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", classes > 1 ? k / (classes - 1.0) : 0.0);
    labels.push_back(k == 0 ? std::string(text) + " (collision)" : std::string(text));
  }
  return labels;
}

void write_class_counts(const ClassCounts& c, const std::filesystem::path& out) {
  if (c.methods.empty()) throw_file_error(out, "no methods to draw class counts of");
  std::vector<std::string> classes = c.classes;
  if (classes.empty()) {
    for (std::size_t k = 0; k < c.methods.front().counts.size(); ++k)
      classes.push_back(k == 0 ? "0 (collision)" : std::to_string(k));
  }
  if (classes.empty()) throw_file_error(out, "no classes to draw counts of");
  std::vector<BarSeries> series;
  for (std::size_t m = 0; m < c.methods.size(); ++m) {
    const MethodCounts& method = c.methods[m];
    if (method.counts.size() != classes.size()) {
      throw_file_error(out, "method \"" + method.method + "\" has " +
                                std::to_string(method.counts.size()) + " class counts; expected " +
                                std::to_string(classes.size()));
    }
    series.push_back({method.method, tab10(m + 1),
                      std::vector<double>(method.counts.begin(), method.counts.end())});
  }
  Canvas canvas(out, c.width_in, c.height_in, c.dpi);
  Axes axes(canvas);
  if (c.log_y) axes.set_y_scale(Scale::kLog10);
  axes.set_title(c.title);
  axes.set_x_label(c.x_label);
  axes.set_y_label("grasps");
  axes.set_y_integer(true);
  axes.add_grouped_bars(std::move(classes), std::move(series));
  axes.draw();
  canvas.save();
}

}  // namespace graspscope::overlays
