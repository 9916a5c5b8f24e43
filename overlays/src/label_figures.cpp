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
constexpr double kPanelGap = 6;  // points between stacked panels
// The narrowest column of method panels side by side, points: narrower, their edges crowd.
constexpr double kMinColumnPt = 2.5 * kPointsPerInch;

std::string format_value(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

std::string plural(std::uint64_t n, const std::string& one, const std::string& many) {
  return format_count(static_cast<std::int64_t>(n)) + " " + (n == 1 ? one : many);
}

void validate(const MetricHistogram& h, const std::filesystem::path& out) {
  const MetricBins& b = h.bins;
  if (b.edges.size() < 2 || b.counts.size() + 1 != b.edges.size() ||
      !std::is_sorted(b.edges.begin(), b.edges.end()) || !(b.edges.front() < b.edges.back()) ||
      !std::all_of(b.edges.begin(), b.edges.end(), [](double e) { return std::isfinite(e); }))
    throw_file_error(out, "the histogram needs n + 1 ascending finite edges for n counts");
  if (!std::all_of(b.counts.begin(), b.counts.end(),
                   [](double c) { return std::isfinite(c) && c >= 0; }))
    throw_file_error(out, "the histogram's counts must be finite and >= 0");
  if (h.log_x && !(b.edges.front() > 0))
    throw_file_error(out, "a log x axis needs histogram edges > 0");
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

// One x range for every panel: the bins, the threshold and every edge that can be placed.
std::pair<double, double> shared_x_limits(const MetricHistogram& h) {
  double x_lo = h.bins.edges.front(), x_hi = h.bins.edges.back();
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

// The histogram and a panel per edge set, sharing the x axis. The method panels lie in columns
// under the histogram, a method a row in each; the last of each column labels the x axis (and the
// histogram too where the columns are more than one, since it spans them).
std::vector<Axes> panels_of(Canvas& canvas, const MetricHistogram& h,
                            std::pair<double, double> x_limits, std::size_t columns) {
  const std::size_t methods = h.edge_sets.size(), panels = 1 + methods;
  std::vector<Axes> axes;
  axes.reserve(panels);
  for (std::size_t i = 0; i < panels; ++i) {
    Axes& a = axes.emplace_back(canvas);
    a.set_smallest_text(h.font_pt);
    a.set_x_scale(h.log_x ? Scale::kLog10 : Scale::kLinear);
    if (h.log_y) a.set_y_scale(Scale::kLog10);
    a.set_x_limits(x_limits.first, x_limits.second);
    a.set_y_label("grasps");
    a.set_y_integer(true);
    const bool last = i == 0 ? methods == 0 : i - 1 + columns >= methods;
    a.set_x_tick_labels(last || (i == 0 && columns > 1));
    if (last) a.set_x_label(h.units.empty() ? h.metric : h.metric + " (" + h.units + ")");
    if (panels > 1) a.set_panel_letter(std::string(1, static_cast<char>('A' + i % 26)));
  }
  return axes;
}

// Where the panels lie on page: stacked (columns 1), or the histogram over the method panels'
// columns, each column stacked; with the smallest page that holds their text.
PageSize arrange(std::vector<Axes>& axes, const Rect& page, std::size_t columns) {
  std::vector<Axes*> all;
  for (Axes& a : axes) all.push_back(&a);
  if (columns == 1) {
    std::vector<double> weights(axes.size(), 1.0);
    weights[0] = 2;  // the histogram itself
    stack_vertically(all, page, kPanelGap, weights);
    return stacked_min_page(all, kPanelGap, weights);
  }
  const std::size_t rows = (axes.size() - 1 + columns - 1) / columns;
  const double top_h = (page.height - rows * kPanelGap) * 2 / (2.0 + rows);
  const double column_w = (page.width - (columns - 1) * kPanelGap) / columns;
  stack_vertically(std::span(all).first(1), {page.x, page.y, page.width, top_h});
  PageSize least = stacked_min_page(std::span(all).first(1), 0);
  double columns_w = (columns - 1) * kPanelGap, columns_h = 0;
  for (std::size_t c = 0; c < columns; ++c) {
    std::vector<Axes*> column;
    for (std::size_t i = 1 + c; i < axes.size(); i += columns) column.push_back(all[i]);
    const double y = page.y + top_h + kPanelGap;
    stack_vertically(column,
                     {page.x + c * (column_w + kPanelGap), y, column_w, page.y + page.height - y},
                     kPanelGap);
    const PageSize one = stacked_min_page(column, kPanelGap);
    columns_w += one.width_pt;
    columns_h = std::max(columns_h, one.height_pt);
  }
  // The histogram gets 2 / (2 + rows) of the height left by the gaps, each row of methods 1.
  const double gaps = rows * kPanelGap;
  const double height =
      std::max(least.height_pt * (2.0 + rows) / 2 + gaps,
               (columns_h + kPanelGap - 2 * gaps / (2.0 + rows)) * (2.0 + rows) / rows);
  return {std::max({least.width_pt, columns_w, columns * kMinColumnPt}), height};
}

// The histogram with the threshold (thesis Figure 3.3).
void add_histogram(Axes& top, const MetricHistogram& h) {
  const MetricBins& b = h.bins;
  std::uint64_t placed = 0;
  for (double c : b.counts) placed += static_cast<std::uint64_t>(c);
  const std::uint64_t values = placed + b.unplaced;
  const std::uint64_t total = values + h.collisions;
  top.set_title(h.title.empty() ? h.metric + " of " + plural(total, "grasp", "grasps") : h.title);
  top.add_bars(
      {b.edges, b.counts, tab10(0), plural(values, "grasp", "grasps") + " not in collision"});
  if (h.threshold && placeable(h, *h.threshold)) {
    VLine arrow{*h.threshold,
                Rgb{0, 0, 0},
                LineStyle::kSolid,
                1.0,
                "threshold " + format_value(*h.threshold),
                ""};
    arrow.arrow = true;
    top.add_vline(std::move(arrow));
  }
  top.add_legend_text(h.collisions == 0 ? std::string("no collisions")
                                        : format_count(static_cast<std::int64_t>(h.collisions)) +
                                              " in collision, not shown");
  if (b.unplaced > 0)
    top.add_legend_text(plural(b.unplaced, "value", "values") + " \u2264 0 not shown (log x)");
  if (h.threshold && !placeable(h, *h.threshold))
    top.add_legend_text("threshold " + format_value(*h.threshold) + " not shown (log x)");
}

// Method m's panel (thesis Figure 3.8): its edges over the same histogram.
// The method's name and edges head its panel, where a legend inside it would cover an edge.
void add_edge_set(Axes& a, const MetricHistogram& h, std::size_t m) {
  const EdgeSet& set = h.edge_sets[m];
  a.add_bars({h.bins.edges, h.bins.counts, kContextBars, ""});
  std::size_t hidden = 0;
  for (double edge : set.edges) {
    if (placeable(h, edge))
      a.add_vline({edge, tab10(m + 1), LineStyle::kSolid, 1.3, "", ""});
    else
      ++hidden;
  }
  std::string title =
      set.method + ": " +
      (set.edges.empty() ? std::string("no edges") : plural(set.edges.size(), "edge", "edges"));
  if (hidden > 0)
    title += ", " + format_count(static_cast<std::int64_t>(hidden)) + " \u2264 0 not shown";
  a.set_title(title);
}

}  // namespace

MetricBins metric_bins(const std::vector<double>& values, int bins, bool log_x,
                       const std::string& what) {
  if (values.empty()) throw Error(what + ": no metric values to draw");
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      std::ostringstream text;
      text << what << ": metric value " << i << " is " << values[i] << "; expected finite values";
      throw Error(text.str());
    }
  }
  if (bins < 1) throw Error(what + ": bins is " + std::to_string(bins) + "; expected >= 1");
  MetricBins b;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (log_x && !(v > 0)) {
      ++b.unplaced;
      continue;
    }
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!std::isfinite(lo)) throw Error(what + ": no metric value > 0 to draw on a log x axis");
  if (hi <= lo) {
    if (log_x) {
      lo /= 2, hi *= 2;
    } else {
      const double half = lo == 0 ? 0.5 : std::abs(lo) * 0.1;
      lo -= half, hi += half;
    }
  }
  b.edges = log_x ? log_edges(lo, hi, bins) : linear_edges(lo, hi, bins);
  b.counts = histogram_counts(values, b.edges);
  return b;
}

void write_metric_histogram(const MetricHistogram& h, const std::filesystem::path& out) {
  validate(h, out);
  const std::size_t methods = h.edge_sets.size();
  // The own page of the panels in columns: the histogram, and 1.3 in a row of methods.
  const auto own_of = [&](std::size_t columns) {
    const std::size_t rows = (methods + columns - 1) / columns;
    return ChartPage{h.width_in,
                     h.height_in > 0
                         ? h.height_in
                         : (methods == 0 ? kStandaloneIn : kTopPanelIn + kMethodPanelIn * rows)};
  };
  // The panels with their content, arranged on the canvas's page.
  const auto build = [&](Canvas& canvas, std::size_t columns, PageSize* least) {
    std::vector<Axes> axes = panels_of(canvas, h, shared_x_limits(h), columns);
    add_histogram(axes.front(), h);
    for (std::size_t m = 0; m < methods; ++m) add_edge_set(axes[m + 1], h, m);
    const PageSize needs =
        arrange(axes, Rect{0, 0, canvas.width_pt(), canvas.height_pt()}, columns);
    if (least != nullptr) *least = needs;
    return axes;
  };
  // At a size, the methods two a row where they fit the width, else one.
  // Where neither fits, the error of the one as wide as the size that needs the least height.
  std::size_t columns = 1;
  ChartPage page = own_of(columns);
  std::optional<std::pair<double, std::string>> shortest;  // its height, points, and error
  for (std::size_t c = !h.size.empty() && methods > 1 ? 2 : 1; !h.size.empty(); --c) {
    const ChartPage own = own_of(c);
    Canvas probe("probe.svg", own.width_in, own.height_in);  // measured on, never saved
    PageSize least;
    build(probe, c, &least);
    try {
      page = fit_chart_page(h.size, own, least, h.dpi);
      columns = c;
      break;
    } catch (const Error& e) {
      const bool as_wide = least.width_pt <= h.size[0] * kPointsPerInch;
      if (!shortest || (as_wide && least.height_pt < shortest->first))
        shortest = {as_wide ? least.height_pt : INFINITY, e.what()};
      if (c == 1) throw Error(shortest->second);
    }
  }
  Canvas canvas(out, page.width_in, page.height_in, h.dpi);
  for (const Axes& a : build(canvas, columns, nullptr)) a.draw();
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
  const auto build = [&](Canvas& canvas) {
    Axes axes(canvas);
    axes.set_smallest_text(c.font_pt);
    if (c.log_y) axes.set_y_scale(Scale::kLog10);
    axes.set_title(c.title);
    axes.set_x_label(c.x_label);
    axes.set_y_label("grasps");
    axes.set_y_integer(true);
    axes.add_grouped_bars(classes, series);
    return axes;
  };
  write_single_chart(out, {c.width_in, c.height_in}, c.size, c.dpi, build);
}

}  // namespace graspscope::overlays
