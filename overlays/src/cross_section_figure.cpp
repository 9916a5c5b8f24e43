#include "graspscope/overlays/cross_section_figure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "chart.hpp"
#include "figure_parts.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::overlays {
namespace {

constexpr Rgb kRawColor{31, 119, 180}, kSmoothedColor{214, 39, 40}, kKernelColor{90, 90, 90};
constexpr double kMargin = 8, kTitleGap = 2, kLineSpacing = 1.25;
constexpr double kTitleFont = 10;  // at least font_pt
constexpr int kKernelSamples = 81;
// The axes' label size, the room left of the plot for the y ticks and label, and the least
// plot width, points.
constexpr double kAxisLabelFont = 11, kAxisRoom = 50, kLeastPlot = 160;

struct Plan {
  CrossSectionFigureLayout figure;
  double title_pt = kTitleFont;
  std::vector<std::string> title;
  Rect frame;  // the axes'
};

double nan() { return std::numeric_limits<double>::quiet_NaN(); }

// The peak's cell on the line: the raw (or smoothed) peak where it lies on it.
bool on_line(const CrossSection& s, const Eigen::Vector2d& peak) {
  return std::abs((s.line.along_row ? peak.y() : peak.x()) - s.across) < 0.5;
}

std::string x_label(const sessions::GraspFunction& f, const CrossSection& s,
                    const CrossSectionFigureOptions& o) {
  const double px_per_cm = o.sigma_m > 0 ? f.sigma_px / o.sigma_m / 100 : 0;
  const char* axis = s.line.along_row ? "x" : "y";
  return px_per_cm > 0 ? format("image %s, px (%.1f px = 1 cm)", axis, px_per_cm)
                       : format("image %s, px", axis);
}

// The axes of the figure, with everything added: the curves, the peaks and the kernel.
Axes axes_of(Canvas& canvas, const Rect& frame, const sessions::GraspFunction& f,
             const CrossSection& s, const CrossSectionFigureOptions& o) {
  Axes axes(canvas, frame);
  axes.set_smallest_text(o.font_pt);
  axes.set_x_label(x_label(f, s, o));
  axes.set_y_label(o.e_name);
  // x: the cells where either curve holds more than a fiftieth of its top, 4 sigma and a cell
  // around them (the whole line where none does), within the line.
  double peak = 0;
  for (std::size_t i = 0; i < s.position.size(); ++i)
    for (const double v : {s.raw[i], s.smoothed[i]})
      if (std::isfinite(v)) peak = std::max(peak, v);
  double lo = s.position.back(), hi = s.position.front();
  for (std::size_t i = 0; i < s.position.size(); ++i)
    for (const double v : {s.raw[i], s.smoothed[i]})
      if (std::isfinite(v) && v > peak / 50) {
        lo = std::min(lo, s.position[i]);
        hi = std::max(hi, s.position[i]);
      }
  const double first = s.position.front() - f.step / 2.0, last = s.position.back() + f.step / 2.0;
  if (lo > hi) lo = first, hi = last;
  const double pad = 4 * f.sigma_px + f.step;
  axes.set_x_limits(std::max(first, lo - pad), std::min(last, hi + pad));
  axes.add_curve({s.position, s.raw, kRawColor, LineStyle::kSolid, 0.8, true, "raw"});
  axes.add_curve({s.position, s.smoothed, kSmoothedColor, LineStyle::kSolid, 2.0, false,
                  format("smoothed, sigma %.1f px", f.sigma_px)});
  // The kernel, centred at the smoothed peak on this line, as tall as the raw curve's top.
  double top = 0, centre = nan(), best = -1;
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    if (std::isfinite(s.raw[i])) top = std::max(top, s.raw[i]);
    if (std::isfinite(s.smoothed[i]) && s.smoothed[i] > best)
      best = s.smoothed[i], centre = s.position[i];
  }
  if (f.sigma_px > 0 && std::isfinite(centre) && top > 0) {
    Curve kernel{{}, {}, kKernelColor, LineStyle::kDotted, 1.2, false, "kernel, scaled"};
    for (int i = 0; i < kKernelSamples; ++i) {
      const double x = centre + (i - kKernelSamples / 2) * 8 * f.sigma_px / (kKernelSamples - 1);
      kernel.x.push_back(x);
      kernel.y.push_back(top * std::exp(-0.5 * std::pow((x - centre) / f.sigma_px, 2)));
    }
    axes.add_curve(std::move(kernel));
  }
  if (std::isfinite(f.raw_peak_value) && on_line(s, f.raw_peak))
    axes.add_vline({s.line.along_row ? f.raw_peak.x() : f.raw_peak.y(), kRawColor,
                    LineStyle::kDashed, 1.0, "", "raw peak"});
  if (std::isfinite(f.smoothed_peak_value) && on_line(s, f.smoothed_peak))
    axes.add_vline({s.line.along_row ? f.smoothed_peak.x() : f.smoothed_peak.y(), kSmoothedColor,
                    LineStyle::kDashed, 1.0, "", "smoothed peak"});
  // y from 0 to the curves' top and the room above it that the legend needs (Axes finds it).
  axes.set_legend(LegendPlace::kBest);
  return axes;
}

Plan plan(const sessions::GraspFunction& f, const CrossSectionFigureOptions& o) {
  Plan p;
  CrossSectionFigureLayout& l = p.figure;
  l.section = cross_section(f, o.line);
  const CrossSection& s = l.section;
  p.title_pt = std::max(kTitleFont, o.font_pt);
  // As wide as the axes' label and the room beside it for the y ticks and label at least (the
  // axes' text keeps its size): the page widens rather than text runs over.
  l.width_pt = std::max(
      o.width_in * kPointsPerInch,
      2 * kMargin +
          std::max(kLeastPlot,
                   kAxisRoom + measure_text(x_label(f, s, o), TextStyle{kAxisLabelFont}).width));
  const std::string through = s.line.index == o.line.index ? "" : ", through the smoothed peak";
  p.title = wrap_words(format("the grasp function along grid %s %d (at %s %.0f px)%s",
                              s.line.along_row ? "row" : "column", s.line.index,
                              s.line.along_row ? "y" : "x", s.across, through.c_str()),
                       TextStyle{p.title_pt}, l.width_pt - 2 * kMargin);
  const double top = kMargin + p.title.size() * kLineSpacing * p.title_pt + kTitleGap;
  l.height_pt = std::max(l.width_pt / 2, top + 210);  // the legend's 4 lines over the curves
  p.frame = {kMargin, top, l.width_pt - 2 * kMargin, l.height_pt - top - kMargin};
  return p;
}

}  // namespace

CrossSection cross_section(const sessions::GraspFunction& f, const CrossSectionLine& line) {
  CrossSection s;
  s.line = line;
  const int lines = line.along_row ? f.raw.rows : f.raw.cols;
  const int cells = line.along_row ? f.raw.cols : f.raw.rows;
  if (s.line.index == -1) {
    if (!std::isfinite(f.smoothed_peak_value))
      throw Error("the grasp function has no smoothed value: no line through its peak");
    const double along =
        line.along_row ? f.smoothed_peak.y() - f.origin.y() : f.smoothed_peak.x() - f.origin.x();
    s.line.index = static_cast<int>(std::lround(along / f.step));
  }
  if (s.line.index < 0 || s.line.index >= lines || cells == 0)
    throw Error(format("%s %d is outside the grasp function's %d x %d grid (rows x columns)",
                       line.along_row ? "row" : "column", s.line.index, f.raw.rows, f.raw.cols));
  for (int k = 0; k < cells; ++k) {
    const int r = line.along_row ? s.line.index : k, c = line.along_row ? k : s.line.index;
    const Eigen::Vector2d centre = f.cell_center(r, c);
    s.position.push_back(line.along_row ? centre.x() : centre.y());
    s.across = line.along_row ? centre.y() : centre.x();
    s.raw.push_back(f.raw.at<double>(r, c));
    s.smoothed.push_back(f.smoothed.at<double>(r, c));
  }
  return s;
}

CrossSectionFigureLayout cross_section_figure_layout(const sessions::GraspFunction& f,
                                                     const CrossSectionFigureOptions& o) {
  Plan p = plan(f, o);
  Canvas measure("layout.png", p.figure.width_pt / kPointsPerInch,
                 p.figure.height_pt / kPointsPerInch, o.dpi);  // measured on, never saved
  const Axes axes = axes_of(measure, p.frame, f, p.figure.section, o);
  p.figure.plot = axes.plot_area();
  std::tie(p.figure.x_lo, p.figure.x_hi) = axes.x_limits();
  std::tie(p.figure.y_lo, p.figure.y_hi) = axes.y_limits();
  return p.figure;
}

void write_cross_section_figure(const sessions::GraspFunction& f,
                                const CrossSectionFigureOptions& o,
                                const std::filesystem::path& out) {
  if (!(o.width_in > 0 && std::isfinite(o.width_in)))
    throw_file_error(out,
                     format("width_in must be a positive number of inches, got %g", o.width_in));
  if (f.raw.type() != CV_64FC1 || f.smoothed.type() != CV_64FC1 ||
      f.raw.size() != f.smoothed.size())
    throw_file_error(out,
                     "the grasp function's raw and smoothed grids must be float64 of one size");
  Plan p;
  try {
    p = plan(f, o);
  } catch (const Error& e) {
    throw_file_error(out, e.what());
  }
  const CrossSectionFigureLayout& l = p.figure;
  Canvas canvas(out, l.width_pt / kPointsPerInch, l.height_pt / kPointsPerInch, o.dpi);
  TextStyle title{p.title_pt};
  title.v_align = VAlign::kTop;
  for (std::size_t i = 0; i < p.title.size(); ++i)
    canvas.draw_text(kMargin, kMargin + i * kLineSpacing * p.title_pt, p.title[i], title);
  const Axes axes = axes_of(canvas, p.frame, f, l.section, o);
  axes.draw();
  canvas.save();
}

}  // namespace graspscope::overlays
