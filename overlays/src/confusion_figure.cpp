#include "graspscope/overlays/confusion_figure.hpp"

#include <algorithm>
#include <cstdio>

#include "chart.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "graspscope/overlays/figure_size.hpp"
#include "text_block.hpp"

namespace graspscope::overlays {
namespace {

std::string format(const char* pattern, double value) {
  char text[48];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

// Dark text on light cells, white on dark ones (relative luminance, sRGB weights).
Rgb text_on(Rgb background) {
  const double y = 0.2126 * background.r + 0.7152 * background.g + 0.0722 * background.b;
  return y > 140 ? Rgb{0, 0, 0} : Rgb{255, 255, 255};
}

// Sizes in points at the figure's own size; with a font size, in proportion, the cells' at it.
constexpr double kTitle = 11, kLabel = 10, kTick = 9, kCell = 8.5;
constexpr double kPad = 4, kGap = 14, kBarWidth = 14, kCellPad = 2;
constexpr char kBarLabel[] = "share of the true bin (%)";

struct Fonts {
  TextStyle title, metrics, tick, cell, axis;
  double bar = 0;  // the colour bar's text, points; 0: its own sizes
};

Fonts fonts_of(double font_pt) {
  const double s = font_pt > 0 ? font_pt / kCell : 1.0;
  Fonts f;
  f.title = {.size_pt = kTitle * s, .bold = true, .h_align = HAlign::kCenter};
  f.metrics = {.size_pt = kLabel * s, .h_align = HAlign::kCenter};
  f.tick = {.size_pt = kTick * s};
  f.cell = {.size_pt = kCell * s, .h_align = HAlign::kCenter, .within = true};
  f.axis = {.size_pt = kLabel * s, .h_align = HAlign::kCenter};
  f.bar = font_pt > 0 ? kTick * s : 0;
  return f;
}

std::string shown(const std::optional<double>& v) {
  return v ? format("%.3f", *v) : std::string("undefined");
}

// The metrics under a model's name, a part a line where they do not fit on one.
std::vector<std::string> metric_lines(const ConfusionPanel& p, const TextStyle& style,
                                      double width) {
  const std::vector<std::string> parts{"accuracy " + shown(p.accuracy),
                                       "MAE " + shown(p.mae) + " bins", "QWK " + shown(p.qwk)};
  std::vector<std::string> lines{parts.front()};
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::string longer = lines.back() + ", " + parts[i];
    if (measure_text(longer, style).width <= width)
      lines.back() = longer;
    else
      lines.back() += ",", lines.push_back(parts[i]);
  }
  return lines;
}

struct PanelPlace {
  Rect grid;                         // the K x K cells
  std::vector<std::string> metrics;  // lines
  double header_top = 0;             // of the name's line
};

struct Layout {
  double width_pt = 0, height_pt = 0;
  std::vector<PanelPlace> panels;
  Rect bar;
  // The row shares as "12.5%", or "13%" where cells are too small for the decimal; the smallest
  // grid whose cells hold their count and share ("100%") at the cells' size.
  const char* share_format = "%.1f%%";
  double least_grid = 0;
};

double line_height(const TextStyle& style) { return kLineSpacing * style.size_pt; }

// The figure with grid points a side, columns models a row.
Layout layout_of(const std::vector<ConfusionPanel>& panels, const std::vector<std::string>& names,
                 const Fonts& f, double grid, std::size_t columns) {
  const std::size_t k = names.size(), n = panels.size();
  double widest_name = 0;
  for (const auto& name : names)
    widest_name = std::max(widest_name, measure_text(name, f.tick).width);
  const double tick_h = measure_text("0", f.tick).height();
  const double axis_h = measure_text("0", f.axis).height();
  const double left = kPad + axis_h + kPad + widest_name + kPad;
  const double bottom = kPad + tick_h + kPad + axis_h + kPad;
  // One header height for every panel: the name's line and the metrics' lines.
  std::size_t metric_rows = 1;
  bool named = false;
  for (const auto& p : panels) {
    metric_rows = std::max(metric_rows, metric_lines(p, f.metrics, grid).size());
    named = named || !p.name.empty();
  }
  const double header =
      kPad + (named ? line_height(f.title) : 0) + metric_rows * line_height(f.metrics) + kPad;
  const double panel_w = left + grid + kPad, panel_h = header + grid + bottom;
  Layout l;
  for (std::size_t m = 0; m < n; ++m) {
    const double x = (m % columns) * (panel_w + kGap), y = (m / columns) * (panel_h + kGap);
    l.panels.push_back(
        {{x + left, y + header, grid, grid}, metric_lines(panels[m], f.metrics, grid), y + kPad});
  }
  const double row_w = std::min(n, columns) * (panel_w + kGap) - kGap;
  l.bar = {row_w + kPad, header, kBarWidth, grid};
  const Rect labels = colorbar_labels_box(l.bar, 0.0, 100.0, kBarLabel, f.bar);
  l.width_pt = std::max(labels.x + labels.width, l.bar.x + l.bar.width) + kPad;
  const std::size_t rows = (n + columns - 1) / columns;
  l.height_pt = std::max(rows * (panel_h + kGap) - kGap, labels.y + labels.height + kPad);
  // A cell holds its two lines, each at most "100.0%" (or "100%") or its count wide.
  std::size_t largest = 0;
  for (const auto& p : panels)
    for (const auto& row : p.counts)
      for (std::size_t c : row) largest = std::max(largest, c);
  const double count_w = measure_text(std::to_string(largest), f.cell).width;
  const auto least_cell = [&](const char* share) {
    return std::max({measure_text(share, f.cell).width + 2 * kCellPad, count_w + 2 * kCellPad,
                     2 * measure_text("0", f.cell).height() + 2 * kCellPad,
                     widest_name + kCellPad});
  };
  const double cell = grid / static_cast<double>(k);
  if (cell < least_cell("100.0%")) l.share_format = "%.0f%%";
  l.least_grid = k * least_cell("100%");
  return l;
}

void draw_panel(Canvas& canvas, const ConfusionPanel& p, const PanelPlace& place,
                const std::vector<std::string>& names, const Fonts& f, const Colormap& map,
                const char* share_format) {
  const Rect& g = place.grid;
  const std::size_t k = names.size();
  const double cell = g.width / static_cast<double>(k);
  double y = place.header_top;
  if (!p.name.empty()) {
    TextStyle title = f.title;
    title.v_align = VAlign::kTop;
    canvas.draw_text(g.x + g.width / 2, y, p.name, title);
    y += line_height(f.title);
  }
  TextStyle metrics = f.metrics;
  metrics.v_align = VAlign::kTop;
  for (const std::string& line : place.metrics) {
    canvas.draw_text(g.x + g.width / 2, y, line, metrics);
    y += line_height(f.metrics);
  }
  canvas.mark(BoxKind::kPanel, g, p.name.empty() ? "confusion matrix" : p.name);
  for (std::size_t t = 0; t < k; ++t) {
    std::size_t row_total = 0;
    for (std::size_t q = 0; q < k; ++q) row_total += p.counts[t][q];
    for (std::size_t q = 0; q < k; ++q) {
      const double share = row_total ? static_cast<double>(p.counts[t][q]) / row_total : 0.0;
      const Rgb color = map.at(share);
      const Rect r{g.x + q * cell, g.y + t * cell, cell, cell};
      canvas.fill_rect(r, color);
      TextStyle text = f.cell;
      text.color = text_on(color);
      text.v_align = VAlign::kBottom;
      canvas.draw_text(r.x + cell / 2, r.y + cell / 2, std::to_string(p.counts[t][q]), text);
      text.v_align = VAlign::kTop;
      canvas.draw_text(r.x + cell / 2, r.y + cell / 2,
                       row_total ? format(share_format, 100 * share) : "-", text);
    }
  }
  const Rgb black{0, 0, 0};
  canvas.stroke_line(g.x, g.y, g.x + g.width, g.y, black, 0.8);
  canvas.stroke_line(g.x, g.y + g.height, g.x + g.width, g.y + g.height, black, 0.8);
  canvas.stroke_line(g.x, g.y, g.x, g.y + g.height, black, 0.8);
  canvas.stroke_line(g.x + g.width, g.y, g.x + g.width, g.y + g.height, black, 0.8);
  TextStyle tick = f.tick;
  tick.h_align = HAlign::kCenter;
  tick.v_align = VAlign::kTop;
  for (std::size_t c = 0; c < k; ++c)
    canvas.draw_text(g.x + (c + 0.5) * cell, g.y + g.height + kPad, names[c], tick);
  tick.h_align = HAlign::kRight;
  tick.v_align = VAlign::kCenter;
  double widest = 0;
  for (std::size_t c = 0; c < k; ++c) {
    canvas.draw_text(g.x - kPad, g.y + (c + 0.5) * cell, names[c], tick);
    widest = std::max(widest, measure_text(names[c], tick).width);
  }
  TextStyle axis = f.axis;
  axis.v_align = VAlign::kTop;
  canvas.draw_text(g.x + g.width / 2,
                   g.y + g.height + kPad + measure_text("0", f.tick).height() + kPad,
                   "predicted bin", axis);
  axis.angle_deg = 90;
  canvas.draw_text(g.x - kPad - widest - kPad - measure_text("0", f.axis).height(),
                   g.y + g.height / 2, "true bin", axis);
}

}  // namespace

void write_confusion_figure(const std::vector<ConfusionPanel>& panels,
                            const ConfusionFigureOptions& options,
                            const std::filesystem::path& out) {
  if (panels.empty()) throw_file_error(out, "no confusion matrix to draw");
  const std::size_t k = panels.front().counts.size();
  for (const auto& p : panels) {
    if (p.counts.size() != k) throw_file_error(out, "the models' matrices differ in size");
    for (const auto& row : p.counts)
      if (row.size() != k) throw_file_error(out, "a confusion matrix must be square");
  }
  std::vector<std::string> names = options.class_names;
  if (names.empty())
    for (std::size_t c = 0; c < k; ++c)
      names.push_back(format("%.1f", k > 1 ? c / (k - 1.0) : 0.0));
  if (names.size() != k) throw_file_error(out, "one class name per class");
  const Colormap map = Colormap::named(options.colormap);
  const Fonts f = fonts_of(options.font_pt);

  // The grid's side: the figure's own (the panel's width less its left labels), or fitted to
  // the size with as many models a row as keeps every cell holding its text.
  const double left = layout_of(panels, names, f, 1, 1).panels[0].grid.x;
  double grid = options.panel_width_in * kPointsPerInch - left - kPad;
  std::size_t columns = panels.size();
  if (!options.size.empty()) {
    for (columns = panels.size();; --columns) {
      // The page at a grid of knob inches, never with cells too small for their text.
      const double least = layout_of(panels, names, f, 1, columns).least_grid;
      const auto page = [&](double knob) {
        const Layout l =
            layout_of(panels, names, f, std::max(knob * kPointsPerInch, least), columns);
        return PageSize{l.width_pt, l.height_pt};
      };
      try {
        grid = std::max(
            fit_to_size(page, grid / kPointsPerInch, options.size, options.dpi) * kPointsPerInch,
            least);
        break;
      } catch (const Error&) {
        if (columns == 1) throw;
      }
    }
  }
  const Layout l = layout_of(panels, names, f, grid, columns);
  Canvas canvas(out, l.width_pt / kPointsPerInch, l.height_pt / kPointsPerInch, options.dpi);
  for (std::size_t m = 0; m < panels.size(); ++m)
    draw_panel(canvas, panels[m], l.panels[m], names, f, map, l.share_format);
  draw_colorbar(canvas, l.bar, map, 0.0, 100.0, kBarLabel, f.bar);
  canvas.save();
}

void write_difference_figure(const std::vector<DifferenceSeries>& series,
                             const DifferenceFigureOptions& options,
                             const std::filesystem::path& out) {
  if (series.empty()) throw_file_error(out, "no predictions to draw");
  const std::size_t n = series.front().counts.size();
  const int k = static_cast<int>((n + 1) / 2);
  std::vector<std::string> categories;
  for (int d = -(k - 1); d <= k - 1; ++d) {
    std::string label = d > 0 ? "+" : "";
    categories.push_back(label.append(std::to_string(d)));
  }
  std::vector<BarSeries> bars;
  for (std::size_t i = 0; i < series.size(); ++i) {
    if (series[i].counts.size() != n) throw_file_error(out, "the models' spreads differ in size");
    double total = 0;
    for (double c : series[i].counts) total += c;
    std::vector<double> share;
    for (double c : series[i].counts) share.push_back(total > 0 ? 100 * c / total : 0.0);
    bars.push_back({series[i].name.empty() ? "predictions" : series[i].name, tab10(i), share});
  }
  const auto build = [&](Canvas& canvas) {
    Axes axes(canvas);
    axes.set_smallest_text(options.font_pt);
    axes.add_grouped_bars(categories, bars);
    axes.set_title("spread around the diagonal");
    axes.set_x_label("predicted bin - true bin");
    axes.set_y_label("samples (%)");
    axes.set_legend(series.size() > 1 ? LegendPlace::kBest : LegendPlace::kNone);
    return axes;
  };
  write_single_chart(out, {6.4, 4.0}, options.size, options.dpi, build);
}

}  // namespace graspscope::overlays
