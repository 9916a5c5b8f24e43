#include "graspscope/overlays/grasp_function_figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "cairo_image.hpp"
#include "chart.hpp"
#include "figure_parts.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "scale_bar.hpp"

namespace graspscope::overlays {
namespace {

constexpr double kGridAlpha = 0.7;  // the E cells over the depth
constexpr int kMaxPixelsPerCell = 16;
constexpr Rgb kPeakColor{228, 26, 28};
constexpr Rgb kChipColor{175, 175, 175};

// Markers, points.
constexpr double kCrossArm = 3.0, kCircleRadius = 6.0, kMarkerLine = 1.6, kHalo = 1.0;

// Layout, points.
constexpr double kMargin = 10, kGap = 10;
constexpr double kTitleBand = 22, kPanelTitleBand = 15, kCaptionLine = 12;
constexpr double kBarGap = 12, kBarWidth = 12, kBarRoom = 48;
constexpr double kLegendLine = 16, kChipWidth = 20, kChipHeight = 11, kLegendSpacing = 14;
constexpr double kTitleFont = 11, kPanelFont = 10, kSmallFont = 9;

// The cells that hold a value in either grid and half a cell around them, within the image; pixel
// (x, y) covers [x - 0.5, x + 0.5].
cv::Rect crop_of(const sessions::GraspFunction& f, const cv::Size& size) {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (int r = 0; r < f.raw.rows; ++r)
    for (int c = 0; c < f.raw.cols; ++c) {
      if (!std::isfinite(f.raw.at<double>(r, c)) && !std::isfinite(f.smoothed.at<double>(r, c)))
        continue;
      const Eigen::Vector2d p = f.cell_center(r, c);
      x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y());
      x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
    }
  if (!(x0 <= x1 && y0 <= y1)) return {0, 0, size.width, size.height};
  const double pad = std::max(f.step, 1);  // the cells' half width and as much again
  const int left = std::clamp(static_cast<int>(std::floor(x0 - pad + 0.5)), 0, size.width - 1);
  const int top = std::clamp(static_cast<int>(std::floor(y0 - pad + 0.5)), 0, size.height - 1);
  const int right = std::clamp(static_cast<int>(std::ceil(x1 + pad + 0.5)), left + 1, size.width);
  const int bottom = std::clamp(static_cast<int>(std::ceil(y1 + pad + 0.5)), top + 1, size.height);
  return {left, top, right - left, bottom - top};
}

struct Layout {
  GraspFunctionFigureLayout figure;
  double caption_top = 0, legend_top = 0;
};

Layout plan(const cv::Mat& depth, const sessions::GraspFunction& f,
            const GraspFunctionFigureOptions& o) {
  Layout plan;
  GraspFunctionFigureLayout& l = plan.figure;
  l.crop = crop_of(f, depth.size());
  l.width_pt = o.width_in * kPointsPerInch;
  const double panel_w =
      std::max(1.0, (l.width_pt - kMargin - kGap - kBarGap - kBarWidth - kBarRoom) / 2);
  l.scale = panel_w / l.crop.width;
  const double panel_h = l.crop.height * l.scale;
  const double top = kMargin + kTitleBand + kPanelTitleBand;
  l.panels[0] = {kMargin, top, panel_w, panel_h};
  l.panels[1] = {kMargin + panel_w + kGap, top, panel_w, panel_h};
  l.colorbar = {l.panels[1].x + panel_w + kBarGap, top, kBarWidth, panel_h};
  plan.caption_top = top + panel_h + 4;
  plan.legend_top = plan.caption_top + 2 * kCaptionLine + 2;
  l.height_pt = plan.legend_top + kLegendLine + kMargin - 4;
  return plan;
}

// grid as an ARGB32 surface of `per_cell` x `per_cell` pixels a cell: the colour map's colour at
// kGridAlpha, transparent where NaN. The alpha is the image's own rather than cairo's
// paint_with_alpha, whose SVG mask covers only the page's extent in the image's units. SVG viewers
// smooth images however the pattern filter is set; with many pixels a cell only its edges soften.
Surface grid_surface(const cv::Mat& grid, const Colormap& map, int per_cell) {
  Surface surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, grid.cols * per_cell, grid.rows * per_cell),
      cairo_surface_destroy);
  cairo_surface_flush(surface.get());
  unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  std::vector<std::uint32_t> cells(grid.cols);
  const auto alpha = static_cast<std::uint32_t>(std::lround(kGridAlpha * 255));
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      const double e = grid.at<double>(r, c);
      const Rgb color = map.at(e);
      auto premultiplied = [&](std::uint8_t v) {
        return std::uint32_t(std::lround(v * alpha / 255.0));
      };
      cells[c] = std::isfinite(e) ? alpha << 24 | premultiplied(color.r) << 16 |
                                        premultiplied(color.g) << 8 | premultiplied(color.b)
                                  : 0u;
    }
    for (int y = r * per_cell; y < (r + 1) * per_cell; ++y) {
      auto* row = reinterpret_cast<std::uint32_t*>(data + y * stride);
      for (int x = 0; x < grid.cols * per_cell; ++x) row[x] = cells[x / per_cell];
    }
  }
  cairo_surface_mark_dirty(surface.get());
  return surface;
}

void draw_cross(cairo_t* cr, double x, double y) {
  for (const auto& [width, color] : {std::pair{kMarkerLine + 2 * kHalo, Rgb{255, 255, 255}},
                                     std::pair{kMarkerLine, kPeakColor}}) {
    cairo_set_line_width(cr, width);
    set_source(cr, color);
    cairo_move_to(cr, x - kCrossArm, y - kCrossArm);
    cairo_line_to(cr, x + kCrossArm, y + kCrossArm);
    cairo_move_to(cr, x - kCrossArm, y + kCrossArm);
    cairo_line_to(cr, x + kCrossArm, y - kCrossArm);
    cairo_stroke(cr);
  }
}

void draw_circle(cairo_t* cr, double x, double y) {
  for (const auto& [width, color] : {std::pair{kMarkerLine + 2 * kHalo, Rgb{255, 255, 255}},
                                     std::pair{kMarkerLine, kPeakColor}}) {
    cairo_set_line_width(cr, width);
    set_source(cr, color);
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y, kCircleRadius, 0, 2 * std::numbers::pi);
    cairo_stroke(cr);
  }
}

// One panel: the faded depth, the grid at kGridAlpha, then the peaks (in points, clipped).
void draw_panel(Canvas& canvas, const GraspFunctionFigureLayout& l, std::size_t index,
                const FadedDepth& background, const cv::Mat& grid, const Colormap& map,
                const sessions::GraspFunction& f) {
  cairo_t* cr = canvas.cr();
  const Rect& p = l.panels[index];
  enter_image_panel(cr, p.x, p.y, p.width, p.height, l.scale, l.crop);
  cairo_translate(cr, 0.5, 0.5);  // pixel centres at integers
  paint_faded_depth(cr, background);
  if (!grid.empty()) {
    const int per_cell = std::clamp(f.step, 1, kMaxPixelsPerCell);
    const Surface cells = grid_surface(grid, map, per_cell);
    cairo_save(cr);
    cairo_translate(cr, f.origin.x() - f.step / 2.0, f.origin.y() - f.step / 2.0);
    cairo_scale(cr, static_cast<double>(f.step) / per_cell, static_cast<double>(f.step) / per_cell);
    cairo_set_source_surface(cr, cells.get(), 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
    cairo_paint(cr);
    cairo_restore(cr);
  }
  cairo_restore(cr);

  cairo_save(cr);
  cairo_rectangle(cr, p.x, p.y, p.width, p.height);
  cairo_clip(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  if (std::isfinite(f.raw_peak_value)) {
    const Eigen::Vector2d at = l.to_canvas(index, f.raw_peak);
    draw_cross(cr, at.x(), at.y());
  }
  if (std::isfinite(f.smoothed_peak_value)) {
    const Eigen::Vector2d at = l.to_canvas(index, f.smoothed_peak);
    draw_circle(cr, at.x(), at.y());
  }
  cairo_restore(cr);
  draw_frame(canvas, p);
}

void check_grid(const cv::Mat& grid, const cv::Mat& raw, const char* name,
                const std::filesystem::path& out) {
  if (grid.type() != CV_64FC1 || grid.size() != raw.size())
    throw_file_error(out, format("the grasp function's %s grid must be %d x %d float64", name,
                                 raw.rows, raw.cols));
}

}  // namespace

Eigen::Vector2d GraspFunctionFigureLayout::to_canvas(std::size_t panel,
                                                     const Eigen::Vector2d& pixel) const {
  return panel_point(panels.at(panel), crop, scale, pixel);
}

GraspFunctionFigureLayout grasp_function_figure_layout(const cv::Mat& depth,
                                                       const sessions::GraspFunction& f,
                                                       const GraspFunctionFigureOptions& o) {
  return plan(depth, f, o).figure;
}

void write_grasp_function_figure(const cv::Mat& depth, const sessions::GraspFunction& f,
                                 const render::CameraIntrinsics& k,
                                 const GraspFunctionFigureOptions& o,
                                 const std::filesystem::path& out) {
  if (depth.empty() || depth.type() != CV_32FC1)
    throw_file_error(out, "the depth image must be a non-empty H x W float32 image of metres");
  // The panels need room beside the margins and the colour bar.
  if (!(o.width_in * kPointsPerInch > 2 * kMargin + kGap + kBarGap + kBarWidth + kBarRoom + 72))
    throw_file_error(
        out, format("width_in must be a number of inches above %.1f, got %g",
                    (2 * kMargin + kGap + kBarGap + kBarWidth + kBarRoom + 72) / kPointsPerInch,
                    o.width_in));
  if (f.raw.type() != CV_64FC1)
    throw_file_error(out, "the grasp function's raw grid must be float64");
  check_grid(f.smoothed, f.raw, "smoothed", out);
  if (f.step < 1)
    throw_file_error(out, format("the grasp function's step must be >= 1 pixel, got %d", f.step));
  const Colormap map = Colormap::named(o.colormap);
  const Layout layout = plan(depth, f, o);
  const GraspFunctionFigureLayout& l = layout.figure;
  Canvas canvas(out, l.width_pt / kPointsPerInch, l.height_pt / kPointsPerInch, o.dpi);
  const FadedDepth background = faded_depth(depth, l.crop);
  draw_panel(canvas, l, 0, background, f.raw, map, f);
  draw_panel(canvas, l, 1, background, f.smoothed, map, f);
  // One scale bar for both panels, which share the crop and the scale.
  draw_scale_bar(canvas, l.panels[1], depth, l.crop, l.scale, k);

  TextStyle title{kTitleFont};
  title.v_align = VAlign::kTop;
  const std::string title_text =
      o.title.empty()
          ? format("grasp function: E over %d x %d grasp centres", f.raw.cols, f.raw.rows)
          : o.title;
  canvas.draw_text(kMargin, kMargin, title_text,
                   fitted(title_text, title, l.width_pt - 2 * kMargin));
  draw_panel_title(canvas, l.panels[0], "A", "raw, best jaw angle per centre", kPanelFont);
  draw_panel_title(canvas, l.panels[1], "B", "smoothed by the pose uncertainty", kPanelFont);

  TextStyle caption{kSmallFont};
  caption.v_align = VAlign::kTop;
  const std::string raw_lines[2] = {
      format("centres %d px apart, %zu grasps scored", f.step, f.grasps_scored), ""};
  const std::string smoothed_lines[2] = {
      format("sigma = %.3g m = %.1f px at %.2f m", o.sigma_m, f.sigma_px, f.grasp_depth),
      o.include_off_object ? "off-object grasps smoothed in" : "on-object grasps only"};
  for (int i = 0; i < 2; ++i) {
    const double y = layout.caption_top + i * kCaptionLine;
    for (const auto& [p, text] :
         {std::pair{&l.panels[0], &raw_lines[i]}, std::pair{&l.panels[1], &smoothed_lines[i]}})
      if (!text->empty()) canvas.draw_text(p->x, y, *text, fitted(*text, caption, p->width));
  }

  // Legend: the two peaks, and the depth's no-return colour where the crop shows some.
  cairo_t* cr = canvas.cr();
  TextStyle text{kSmallFont};
  text.v_align = VAlign::kCenter;
  const double y = layout.legend_top + kLegendLine / 2;
  double x = kMargin;
  const auto item = [&](const std::string& label, auto draw_chip) {
    draw_chip(Rect{x, y - kChipHeight / 2, kChipWidth, kChipHeight});
    canvas.draw_text(x + kChipWidth + 4, y, label, text);
    x += kChipWidth + 4 + measure_text(label, text).width + kLegendSpacing;
  };
  const auto peak = [&](const char* what, double value) {
    return std::isfinite(value) ? format("%s (E %.2f)", what, value) : format("%s: none", what);
  };
  item(peak("raw peak", f.raw_peak_value), [&](const Rect& chip) {
    canvas.fill_rect(chip, kChipColor);
    cairo_save(cr);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    draw_cross(cr, chip.x + chip.width / 2, chip.y + chip.height / 2);
    cairo_restore(cr);
  });
  item(peak("smoothed peak", f.smoothed_peak_value), [&](const Rect& chip) {
    canvas.fill_rect(chip, kChipColor);
    cairo_save(cr);
    draw_circle(cr, chip.x + chip.width / 2, chip.y + chip.height / 2);
    cairo_restore(cr);
  });
  if (has_no_return(depth, l.crop))
    item("no return", [&](const Rect& chip) { canvas.fill_rect(chip, faded(kNoReturnColor)); });

  draw_colorbar(canvas, l.colorbar, map, 0.0, 1.0, "expected quality");
  canvas.save();
}

}  // namespace graspscope::overlays
