#include "graspscope/overlays/confusion_figure.hpp"

#include <algorithm>
#include <cstdio>

#include "chart.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/colormap.hpp"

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

constexpr double kTitle = 11, kLabel = 10, kTick = 9, kCell = 8.5;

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

  // Layout in points: per panel a square grid with room for ticks and labels; a colour bar.
  const double panel_pt = options.panel_width_in * kPointsPerInch;
  const double left = 58, top = 44, bottom = 48, gap = 26, bar_room = 70;
  const double grid = panel_pt - left - 10;
  const double width_pt = panels.size() * panel_pt + (panels.size() - 1) * gap + bar_room;
  const double height_pt = top + grid + bottom;
  Canvas canvas(out, width_pt / kPointsPerInch, height_pt / kPointsPerInch, options.dpi);
  const double cell = grid / static_cast<double>(k);
  const Rgb black{0, 0, 0};

  for (std::size_t m = 0; m < panels.size(); ++m) {
    const ConfusionPanel& p = panels[m];
    const double x0 = m * (panel_pt + gap) + left, y0 = top;
    TextStyle title{kTitle};
    title.bold = true;
    title.h_align = HAlign::kCenter;
    title.v_align = VAlign::kBottom;
    const auto shown = [](const std::optional<double>& v) {
      return v ? format("%.3f", *v) : std::string("undefined");
    };
    std::string metrics = "accuracy ";
    metrics.append(shown(p.accuracy)).append(", MAE ").append(shown(p.mae));
    metrics.append(" bins, QWK ").append(shown(p.qwk));
    if (!p.name.empty()) {
      canvas.draw_text(x0 + grid / 2, y0 - 20, p.name, title);
      title.bold = false;
      title.size_pt = kLabel;
      canvas.draw_text(x0 + grid / 2, y0 - 5, metrics, title);
    } else {
      canvas.draw_text(x0 + grid / 2, y0 - 8, metrics, title);
    }
    for (std::size_t t = 0; t < k; ++t) {
      std::size_t row_total = 0;
      for (std::size_t q = 0; q < k; ++q) row_total += p.counts[t][q];
      for (std::size_t q = 0; q < k; ++q) {
        const double share = row_total ? static_cast<double>(p.counts[t][q]) / row_total : 0.0;
        const Rgb color = map.at(share);
        const Rect r{x0 + q * cell, y0 + t * cell, cell, cell};
        canvas.fill_rect(r, color);
        TextStyle text{kCell};
        text.color = text_on(color);
        text.h_align = HAlign::kCenter;
        text.v_align = VAlign::kBottom;
        canvas.draw_text(r.x + cell / 2, r.y + cell / 2, std::to_string(p.counts[t][q]), text);
        text.v_align = VAlign::kTop;
        canvas.draw_text(r.x + cell / 2, r.y + cell / 2,
                         row_total ? format("%.1f%%", 100 * share) : "-", text);
      }
    }
    // Frame, ticks and axis labels.
    canvas.stroke_line(x0, y0, x0 + grid, y0, black, 0.8);
    canvas.stroke_line(x0, y0 + grid, x0 + grid, y0 + grid, black, 0.8);
    canvas.stroke_line(x0, y0, x0, y0 + grid, black, 0.8);
    canvas.stroke_line(x0 + grid, y0, x0 + grid, y0 + grid, black, 0.8);
    TextStyle tick{kTick};
    tick.h_align = HAlign::kCenter;
    tick.v_align = VAlign::kTop;
    for (std::size_t c = 0; c < k; ++c)
      canvas.draw_text(x0 + (c + 0.5) * cell, y0 + grid + 4, names[c], tick);
    tick.h_align = HAlign::kRight;
    tick.v_align = VAlign::kCenter;
    for (std::size_t c = 0; c < k; ++c)
      canvas.draw_text(x0 - 4, y0 + (c + 0.5) * cell, names[c], tick);
    TextStyle axis{kLabel};
    axis.h_align = HAlign::kCenter;
    axis.v_align = VAlign::kBottom;
    canvas.draw_text(x0 + grid / 2, y0 + grid + bottom - 6, "predicted bin", axis);
    axis.angle_deg = 90;
    axis.v_align = VAlign::kTop;
    canvas.draw_text(x0 - left + 4, y0 + grid / 2, "true bin", axis);
  }
  const double bar_x = panels.size() * panel_pt + (panels.size() - 1) * gap + 4;
  draw_colorbar(canvas, {bar_x, top, 14, grid}, map, 0.0, 100.0, "share of the true bin (%)");
  canvas.save();
}

void write_difference_figure(const std::vector<DifferenceSeries>& series,
                             const std::filesystem::path& out, double dpi) {
  if (series.empty()) throw_file_error(out, "no predictions to draw");
  const std::size_t n = series.front().counts.size();
  const int k = static_cast<int>((n + 1) / 2);
  std::vector<std::string> categories;
  for (int d = -(k - 1); d <= k - 1; ++d) {
    std::string label = d > 0 ? "+" : "";
    categories.push_back(label.append(std::to_string(d)));
  }
  Canvas canvas(out, 6.4, 4.0, dpi);
  Axes axes(canvas);
  std::vector<BarSeries> bars;
  for (std::size_t i = 0; i < series.size(); ++i) {
    if (series[i].counts.size() != n) throw_file_error(out, "the models' spreads differ in size");
    double total = 0;
    for (double c : series[i].counts) total += c;
    std::vector<double> share;
    for (double c : series[i].counts) share.push_back(total > 0 ? 100 * c / total : 0.0);
    bars.push_back({series[i].name.empty() ? "predictions" : series[i].name, tab10(i), share});
  }
  axes.add_grouped_bars(categories, bars);
  axes.set_title("spread around the diagonal");
  axes.set_x_label("predicted bin - true bin");
  axes.set_y_label("samples (%)");
  axes.set_legend(series.size() > 1 ? LegendPlace::kBest : LegendPlace::kNone);
  axes.draw();
  canvas.save();
}

}  // namespace graspscope::overlays
