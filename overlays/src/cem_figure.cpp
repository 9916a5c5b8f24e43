#include "graspscope/overlays/cem_figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "cairo_image.hpp"
#include "chart.hpp"
#include "figure_parts.hpp"
#include "grasp_glyph.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "scale_bar.hpp"

namespace graspscope::overlays {
namespace {

using sessions::CemCandidate;
using sessions::CemIteration;
using sessions::CemResult;

constexpr double kPadPixels = 20;   // image pixels shown around the candidates
constexpr double kMinAspect = 0.6;  // the crop's short side at least this share of its long side
constexpr int kMaxColumns = 4;      // snapshot panels in a row of the grid
constexpr Rgb kBestColor{228, 26, 28};
constexpr Rgb kOutlierColor{228, 26, 28};
constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kEliteOutline{0, 0, 0};     // shows on the near (white) objects and the grey table
constexpr Rgb kChipColor{175, 175, 175};  // legend samples on about the faded table's grey

// Lines, points (divided by the scale inside an image panel).
constexpr double kCandidateLine = 1.0;
constexpr double kEliteLine = 1.5;
constexpr double kHalo = 0.55;  // the elites' and the crosses' outlines, each side of the line
constexpr double kBestLine = 3.0;
constexpr double kCrossArm = 3.2;
constexpr double kCrossLine = 1.4;

// Layout, points.
constexpr double kMargin = 10;
constexpr double kRowLabelBand = 16;  // the comparison's row names, left of the panels
constexpr double kGap = 8;            // between panels of a row
constexpr double kTitleBand = 22;     // the figure title
constexpr double kPanelTitleBand = 15;
constexpr double kCaptionBand = 18;
constexpr double kBarGap = 12, kBarWidth = 12, kBarRoom = 48;  // colour bar, ticks and label
constexpr double kLegendLine = 16;
constexpr double kChipWidth = 20, kChipHeight = 11, kLegendSpacing = 14;
constexpr double kTitleFont = 11, kPanelFont = 9, kSmallFont = 9;

std::string panel_letter(std::size_t i) {
  std::string letter;
  for (std::size_t n = i + 1; n > 0; n = (n - 1) / 26)
    letter.insert(letter.begin(), static_cast<char>('A' + (n - 1) % 26));
  return letter;
}

// The image region glyphs cover (jaw bars included), in pixel coordinates.
struct Extent {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
  double x1 = -x0, y1 = -x0;
  bool empty() const { return !(x0 <= x1 && y0 <= y1); }
  void add(const Eigen::Vector2d& p) {
    if (!p.allFinite()) return;
    x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
  }
  void add(const sessions::Grasp2D& g, const render::CameraIntrinsics& k,
           const sessions::Gripper& gripper) {
    sessions::Grasp2D jaw = g;
    jaw.width = gripper.jaw_length;
    const double half_bar = jaw.width_px(k) / 2;
    for (const Eigen::Vector2d& p : g.endpoints(k)) {
      add(p - Eigen::Vector2d(half_bar, half_bar));
      add(p + Eigen::Vector2d(half_bar, half_bar));
    }
  }
};

// The padded extent, widened to a readable aspect and kept within the image; pixel (x, y) covers
// [x - 0.5, x + 0.5].
cv::Rect crop_of(const Extent& e, const cv::Size& size) {
  if (e.empty()) return {0, 0, size.width, size.height};
  double x0 = e.x0 - kPadPixels + 0.5, x1 = e.x1 + kPadPixels + 0.5;
  double y0 = e.y0 - kPadPixels + 0.5, y1 = e.y1 + kPadPixels + 0.5;
  const double w = x1 - x0, h = y1 - y0;
  if (h < kMinAspect * w) y0 -= (kMinAspect * w - h) / 2, y1 += (kMinAspect * w - h) / 2;
  if (w < kMinAspect * h) x0 -= (kMinAspect * h - w) / 2, x1 += (kMinAspect * h - w) / 2;
  fit_into(x0, x1, size.width);
  fit_into(y0, y1, size.height);
  const int left = std::clamp(static_cast<int>(std::floor(x0)), 0, size.width - 1);
  const int top = std::clamp(static_cast<int>(std::floor(y0)), 0, size.height - 1);
  const int right = std::clamp(static_cast<int>(std::ceil(x1)), left + 1, size.width);
  const int bottom = std::clamp(static_cast<int>(std::ceil(y1)), top + 1, size.height);
  return {left, top, right - left, bottom - top};
}

enum class Marker { kCandidate, kElite, kOutlier, kBest, kNoReturn };
struct LegendItem {
  Marker marker;
  std::string text;
  double width = 0;  // chip, gap and text, points
};

struct Plan {
  CemFigureLayout layout;
  std::string title;
  std::vector<LegendItem> legend;
  std::vector<std::vector<std::size_t>> legend_lines;  // indices into legend
  double legend_top = 0;
};

// Lays out `panels` panels showing the crop, `columns` a row, the legend wrapped to the width.
Plan plan_grid(const cv::Mat& depth, const Extent& extent, int panels, int columns, bool row_labels,
               std::string title, const char* best_text, const CemFigureOptions& o) {
  const int rows = (panels + columns - 1) / columns;
  Plan plan;
  CemFigureLayout& l = plan.layout;
  l.crop = crop_of(extent, depth.size());
  l.columns = columns;
  const double panel_w = o.panel_width_in * kPointsPerInch;
  l.scale = panel_w / l.crop.width;
  const double panel_h = l.crop.height * l.scale;
  const double left = kMargin + (row_labels ? kRowLabelBand : 0);
  const double grid_w = columns * panel_w + (columns - 1) * kGap;
  l.width_pt = left + grid_w + kBarGap + kBarWidth + kBarRoom;
  const double grid_top = kMargin + kTitleBand;
  for (int i = 0; i < panels; ++i) {
    const int r = i / columns, c = i % columns;
    l.panels.push_back({left + c * (panel_w + kGap),
                        grid_top + r * (kPanelTitleBand + panel_h + kCaptionBand) + kPanelTitleBand,
                        panel_w, panel_h});
  }
  double right = 0, bottom = 0;
  for (const Rect& p : l.panels) right = std::max(right, p.x + p.width);
  for (const Rect& p : l.panels) bottom = std::max(bottom, p.y + p.height);
  l.colorbar = {right + kBarGap, l.panels.front().y, kBarWidth, bottom - l.panels.front().y};

  plan.legend = {{Marker::kCandidate, "candidate"},
                 {Marker::kElite, "elite (refits the mixture)"},
                 {Marker::kOutlier, "outlier (dropped by the guard)"},
                 {Marker::kBest, best_text}};
  if (has_no_return(depth, l.crop)) plan.legend.push_back({Marker::kNoReturn, "no return"});
  const double legend_w = l.width_pt - 2 * kMargin;
  for (std::size_t i = 0; i < plan.legend.size(); ++i) {
    LegendItem& item = plan.legend[i];
    item.width = kChipWidth + 4 + measure_text(item.text, TextStyle{kSmallFont}).width;
    double used = -kLegendSpacing;
    if (!plan.legend_lines.empty())
      for (std::size_t j : plan.legend_lines.back()) used += plan.legend[j].width + kLegendSpacing;
    if (plan.legend_lines.empty() || used + kLegendSpacing + item.width > legend_w)
      plan.legend_lines.emplace_back();
    plan.legend_lines.back().push_back(i);
  }
  plan.legend_top = grid_top + rows * (kPanelTitleBand + panel_h + kCaptionBand) + 2;
  l.height_pt = plan.legend_top + plan.legend_lines.size() * kLegendLine + kMargin - 4;
  plan.title = std::move(title);
  return plan;
}

Extent extent_of(const std::vector<const CemResult*>& runs, const render::CameraIntrinsics& k,
                 const sessions::Gripper& gripper) {
  Extent e;
  for (const CemResult* run : runs)
    if (run)
      for (const CemIteration& it : run->iterations)
        for (const CemCandidate& c : it.candidates) e.add(c.grasp, k, gripper);
  return e;
}

std::string grid_title(const CemResult& cem) {
  const std::size_t n = cem.iterations.size();
  if (n <= 1) return "CEM seeds coloured by expected quality";
  return format("CEM: the seeds and %zu iteration%s, coloured by expected quality", n - 1,
                n == 2 ? "" : "s");
}

std::string comparison_title(const std::vector<std::string>& names) {
  std::string title;
  for (std::size_t i = 0; i < names.size(); ++i) title.append(i ? " vs " : "").append(names[i]);
  return title.append(" through the CEM, coloured by expected quality");
}

Plan plan_cem(const cv::Mat& depth, const CemResult& cem, const render::CameraIntrinsics& k,
              const sessions::Gripper& gripper, const CemFigureOptions& o) {
  const int n = std::max<int>(1, static_cast<int>(cem.iterations.size()));
  const int columns = std::min(n, kMaxColumns);
  return plan_grid(depth, extent_of({&cem}, k, gripper), n, columns, false,
                   o.title.empty() ? grid_title(cem) : o.title, "best grasp", o);
}

int comparison_columns(const std::vector<const CemResult*>& runs) {
  std::size_t n = 0;
  for (const CemResult* run : runs)
    if (run) n = std::max(n, run->iterations.size());
  return static_cast<int>(n) + 1;
}

Plan plan_comparison(const cv::Mat& depth, const std::vector<std::string>& names,
                     const std::vector<const CemResult*>& runs, const render::CameraIntrinsics& k,
                     const sessions::Gripper& gripper, const CemFigureOptions& o) {
  const int columns = comparison_columns(runs);
  return plan_grid(depth, extent_of(runs, k, gripper),
                   std::max<int>(1, static_cast<int>(runs.size())) * columns, columns, true,
                   o.title.empty() ? comparison_title(names) : o.title, "final grasp", o);
}

// What both figures check first; Error naming out.
void check_input(const cv::Mat& depth, const CemFigureOptions& o,
                 const std::filesystem::path& out) {
  if (depth.empty() || depth.type() != CV_32FC1)
    throw_file_error(out, "the depth image must be a non-empty H x W float32 image of metres");
  if (!(o.panel_width_in > 0 && std::isfinite(o.panel_width_in)))
    throw_file_error(out, format("panel_width_in must be a positive number of inches, got %g",
                                 o.panel_width_in));
}

// which: how messages name the run ("the CEM result ", "CEM run \"NAME\" ").
void check_run(const CemResult& cem, const std::filesystem::path& out, const std::string& which) {
  if (cem.iterations.empty()) throw_file_error(out, which + "has no iterations to draw");
  for (std::size_t i = 0; i < cem.iterations.size(); ++i)
    for (std::size_t j = 0; j < cem.iterations[i].candidates.size(); ++j) {
      const sessions::Grasp2D& g = cem.iterations[i].candidates[j].grasp;
      if (!(g.center.allFinite() && std::isfinite(g.angle) && g.depth > 0 &&
            std::isfinite(g.depth) && g.width > 0 && std::isfinite(g.width)))
        throw_file_error(
            out,
            format("%siteration %zu, candidate %zu: its grasp cannot be drawn (centre (%g, "
                   "%g) px, angle %g rad, depth %g m, width %g m; expected a finite centre "
                   "and angle and a positive depth and width)",
                   which.c_str(), i, j, g.center.x(), g.center.y(), g.angle, g.depth, g.width));
    }
  if (cem.best_iteration >= cem.iterations.size() ||
      cem.best_index >= cem.iterations[cem.best_iteration].candidates.size())
    throw_file_error(out, format("%sits best grasp (iteration %zu, candidate %zu) does not exist",
                                 which.c_str(), cem.best_iteration, cem.best_index));
}

// Enters the panel in image pixel coordinates (pixel centres at integers) over the faded depth;
// cairo_restore leaves it.
void enter_depth_panel(cairo_t* cr, const CemFigureLayout& l, const Rect& p,
                       const FadedDepth& background) {
  enter_image_panel(cr, p.x, p.y, p.width, p.height, l.scale, l.crop);
  cairo_translate(cr, 0.5, 0.5);
  paint_faded_depth(cr, background);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  // Hundreds of glyphs: cairo's 4 x 4 supersampled coverage looks the same on lines of 1-3 pt as
  // its default (a 256 x 15 grid) and rasterises them in about 60% of the time (PNG only).
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_FAST);
}

// An x of arm half-width arm around (x, y), in the current units.
void draw_cross(cairo_t* cr, double x, double y, double arm) {
  cairo_move_to(cr, x - arm, y - arm);
  cairo_line_to(cr, x + arm, y + arm);
  cairo_move_to(cr, x - arm, y + arm);
  cairo_line_to(cr, x + arm, y - arm);
  cairo_stroke(cr);
}

void draw_outlier(cairo_t* cr, double x, double y, double unit) {
  cairo_set_line_width(cr, (kCrossLine + 2 * kHalo) * unit);
  set_source(cr, kWhite);
  draw_cross(cr, x, y, kCrossArm * unit);
  cairo_set_line_width(cr, kCrossLine * unit);
  set_source(cr, kOutlierColor);
  draw_cross(cr, x, y, kCrossArm * unit);
}

void draw_best(cairo_t* cr, const sessions::Grasp2D& g, const render::CameraIntrinsics& k,
               const sessions::Gripper& gripper, double scale) {
  cairo_set_line_width(cr, kBestLine / scale);
  set_source(cr, kBestColor);
  draw_grasp(cr, g, k, gripper);
}

// The candidates of one iteration in ascending E, elites outlined, outliers crossed. Elites next
// to each other in that order with one colour are outlined together, then drawn: where they
// overlap they merge into one outlined shape.
void draw_candidates(cairo_t* cr, const CemIteration& it, const Colormap& map,
                     const render::CameraIntrinsics& k, const sessions::Gripper& gripper,
                     double scale) {
  const std::vector<CemCandidate>& cs = it.candidates;
  std::vector<std::size_t> order(cs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return cs[a].quality.expected < cs[b].quality.expected;
  });
  const auto color_of = [&](std::size_t i) { return map.at(cs[order[i]].quality.expected); };
  std::vector<GlyphStroke> strokes;
  for (std::size_t begin = 0, end = 0; begin < order.size(); begin = end) {
    const Rgb color = color_of(begin);
    if (!cs[order[begin]].elite) {
      strokes.push_back({&cs[order[begin]].grasp, color, kCandidateLine / scale});
      end = begin + 1;
      continue;
    }
    for (end = begin; end < order.size() && cs[order[end]].elite && color_of(end) == color; ++end)
      strokes.push_back({&cs[order[end]].grasp, kEliteOutline, (kEliteLine + 2 * kHalo) / scale});
    for (std::size_t i = begin; i < end; ++i)
      strokes.push_back({&cs[order[i]].grasp, color, kEliteLine / scale});
  }
  draw_grasps(cr, strokes, k, gripper);
  for (const CemCandidate& c : cs)
    if (c.outlier) draw_outlier(cr, c.grasp.center.x(), c.grasp.center.y(), 1 / scale);
}

std::string iteration_text(const CemIteration& it, bool long_form) {
  std::string text = it.index == 0 ? "seeds: " : "iteration " + std::to_string(it.index) + ": ";
  if (it.candidates.empty()) return text.append("no candidates");
  double best = -std::numeric_limits<double>::infinity();
  for (const CemCandidate& c : it.candidates) best = std::max(best, c.quality.expected);
  text.append(std::to_string(it.candidates.size()));
  if (long_form || it.index == 0)
    text.append(it.candidates.size() == 1 ? " candidate" : " candidates");
  return text.append(format(", best E %.2f", best));
}

std::string best_caption(const char* what, const CemCandidate& best) {
  return format("%s (red): depth %.3f m, E = %.3f", what, best.grasp.depth, best.quality.expected);
}

void draw_legend(Canvas& canvas, const Plan& plan, const Colormap& map) {
  cairo_t* cr = canvas.cr();
  TextStyle text{kSmallFont};
  text.v_align = VAlign::kCenter;
  for (std::size_t line = 0; line < plan.legend_lines.size(); ++line) {
    const double y = plan.legend_top + (line + 0.5) * kLegendLine;
    double x = plan.layout.panels.front().x;
    for (std::size_t i : plan.legend_lines[line]) {
      const LegendItem& item = plan.legend[i];
      const Rect chip{x, y - kChipHeight / 2, kChipWidth, kChipHeight};
      canvas.fill_rect(chip, item.marker == Marker::kNoReturn ? faded(kNoReturnColor) : kChipColor);
      const double cx = x + kChipWidth / 2;
      cairo_save(cr);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
      switch (item.marker) {
        case Marker::kCandidate:
          cairo_set_line_width(cr, kCandidateLine);
          set_source(cr, map.at(0.5));
          draw_legend_glyph(cr, cx, y);
          break;
        case Marker::kElite:
          cairo_set_line_width(cr, kEliteLine + 2 * kHalo);
          set_source(cr, kEliteOutline);
          draw_legend_glyph(cr, cx, y);
          cairo_set_line_width(cr, kEliteLine);
          set_source(cr, map.at(0.8));
          draw_legend_glyph(cr, cx, y);
          break;
        case Marker::kOutlier:
          draw_outlier(cr, cx, y, 1);
          break;
        case Marker::kBest:
          cairo_set_line_width(cr, kBestLine);
          set_source(cr, kBestColor);
          draw_legend_glyph(cr, cx, y);
          break;
        case Marker::kNoReturn:
          break;
      }
      cairo_restore(cr);
      canvas.draw_text(x + kChipWidth + 4, y, item.text, text);
      x += item.width + kLegendSpacing;
    }
  }
}

void draw_title_and_bar(Canvas& canvas, const Plan& plan, const Colormap& map) {
  const CemFigureLayout& l = plan.layout;
  TextStyle title{kTitleFont};
  title.v_align = VAlign::kTop;
  canvas.draw_text(l.panels.front().x, kMargin, plan.title,
                   fitted(plan.title, title, l.width_pt - l.panels.front().x - kMargin));
  draw_colorbar(canvas, l.colorbar, map, 0.0, 1.0, "expected quality");
}

}  // namespace

Eigen::Vector2d CemFigureLayout::to_canvas(std::size_t panel, const Eigen::Vector2d& pixel) const {
  return panel_point(panels.at(panel), crop, scale, pixel);
}

CemFigureLayout cem_figure_layout(const cv::Mat& depth, const sessions::CemResult& cem,
                                  const render::CameraIntrinsics& k,
                                  const sessions::Gripper& gripper, const CemFigureOptions& o) {
  return plan_cem(depth, cem, k, gripper, o).layout;
}

CemFigureLayout cem_comparison_layout(const cv::Mat& depth,
                                      const std::vector<const sessions::CemResult*>& runs,
                                      const render::CameraIntrinsics& k,
                                      const sessions::Gripper& gripper, const CemFigureOptions& o) {
  return plan_comparison(depth, std::vector<std::string>(runs.size()), runs, k, gripper, o).layout;
}

void write_cem_figure(const cv::Mat& depth, const sessions::CemResult& cem,
                      const render::CameraIntrinsics& k, const sessions::Gripper& gripper,
                      const CemFigureOptions& o, const std::filesystem::path& out) {
  check_input(depth, o, out);
  check_run(cem, out, "the CEM result ");
  const Colormap map = Colormap::named(o.colormap);
  const Plan plan = plan_cem(depth, cem, k, gripper, o);
  const CemFigureLayout& l = plan.layout;
  Canvas canvas(out, l.width_pt / kPointsPerInch, l.height_pt / kPointsPerInch, o.dpi);
  cairo_t* cr = canvas.cr();
  const FadedDepth background = faded_depth(depth, l.crop);

  const std::size_t last = cem.iterations.size() - 1;
  for (std::size_t i = 0; i <= last; ++i) {
    const Rect& p = l.panels[i];
    enter_depth_panel(cr, l, p, background);
    draw_candidates(cr, cem.iterations[i], map, k, gripper, l.scale);
    if (i == last) draw_best(cr, cem.best().grasp, k, gripper, l.scale);
    cairo_restore(cr);
    draw_frame(canvas, p);
    draw_panel_title(canvas, p, panel_letter(i), iteration_text(cem.iterations[i], i == 0),
                     kPanelFont);
  }
  // One scale bar for all the panels, which share the crop and the scale: in the last.
  const Rect& p = l.panels[last];
  draw_scale_bar(canvas, p, depth, l.crop, l.scale, k);
  TextStyle caption{kSmallFont};
  caption.v_align = VAlign::kTop;
  const std::string text = best_caption("best grasp", cem.best());
  canvas.draw_text(p.x, p.y + p.height + 4, text, fitted(text, caption, p.width));
  draw_title_and_bar(canvas, plan, map);
  draw_legend(canvas, plan, map);
  canvas.save();
}

void write_cem_comparison_figure(const cv::Mat& depth, const std::vector<std::string>& names,
                                 const std::vector<const sessions::CemResult*>& runs,
                                 const render::CameraIntrinsics& k,
                                 const sessions::Gripper& gripper, const CemFigureOptions& o,
                                 const std::filesystem::path& out) {
  check_input(depth, o, out);
  if (runs.empty()) throw_file_error(out, "no CEM runs to compare");
  if (names.size() != runs.size())
    throw_file_error(out, format("one name per CEM run is needed: %zu names for %zu runs",
                                 names.size(), runs.size()));
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::string which = "CEM run \"" + names[r] + "\" ";
    if (!runs[r]) throw_file_error(out, which + "is missing (null)");
    check_run(*runs[r], out, which);
  }
  const Colormap map = Colormap::named(o.colormap);
  const Plan plan = plan_comparison(depth, names, runs, k, gripper, o);
  const CemFigureLayout& l = plan.layout;
  Canvas canvas(out, l.width_pt / kPointsPerInch, l.height_pt / kPointsPerInch, o.dpi);
  cairo_t* cr = canvas.cr();
  const FadedDepth background = faded_depth(depth, l.crop);

  std::size_t letter = 0;
  TextStyle caption{kSmallFont};
  caption.v_align = VAlign::kTop;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const CemResult& run = *runs[r];
    const auto panel = [&](std::size_t c) -> const Rect& { return l.panels[r * l.columns + c]; };
    for (std::size_t i = 0; i < run.iterations.size(); ++i) {
      enter_depth_panel(cr, l, panel(i), background);
      draw_candidates(cr, run.iterations[i], map, k, gripper, l.scale);
      cairo_restore(cr);
      draw_frame(canvas, panel(i));
      draw_panel_title(canvas, panel(i), panel_letter(letter++),
                       iteration_text(run.iterations[i], i == 0), kPanelFont);
    }
    const Rect& final_panel = panel(l.columns - 1);
    enter_depth_panel(cr, l, final_panel, background);
    draw_best(cr, run.best().grasp, k, gripper, l.scale);
    cairo_restore(cr);
    draw_frame(canvas, final_panel);
    draw_panel_title(canvas, final_panel, panel_letter(letter++),
                     run.best_iteration == 0 ? std::string("final grasp (seeds)")
                                             : format("final grasp (iteration %d)",
                                                      run.iterations[run.best_iteration].index),
                     kPanelFont);
    if (r + 1 == runs.size()) draw_scale_bar(canvas, final_panel, depth, l.crop, l.scale, k);
    const std::string text = best_caption("final", run.best());
    canvas.draw_text(final_panel.x, final_panel.y + final_panel.height + 4, text,
                     fitted(text, caption, final_panel.width));

    // The run's name along the left of its row, reading upwards.
    const Rect& first = panel(0);
    TextStyle name{10};
    name.bold = true;
    name.h_align = HAlign::kCenter;
    name.v_align = VAlign::kBottom;
    name.angle_deg = 90;
    canvas.draw_text(first.x - 4, first.y + first.height / 2, names[r],
                     fitted(names[r], name, first.height));
  }
  draw_title_and_bar(canvas, plan, map);
  draw_legend(canvas, plan, map);
  canvas.save();
}

}  // namespace graspscope::overlays
