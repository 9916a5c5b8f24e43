#include "graspscope/overlays/quality_figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "cairo_image.hpp"
#include "chart.hpp"
#include "figure_parts.hpp"
#include "grasp_glyph.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "scale_bar.hpp"

namespace graspscope::overlays {
namespace {

constexpr double kPadPixels = 40;  // image pixels shown around the grasps
constexpr Rgb kBestColor{228, 26, 28};

// The part of the image the grasps cover, padded, within the image.
cv::Rect grasp_region(const std::vector<sessions::Grasp2D>& grasps,
                      const render::CameraIntrinsics& k, const cv::Size& size) {
  if (grasps.empty()) return {0, 0, size.width, size.height};
  double x0 = size.width, y0 = size.height, x1 = 0, y1 = 0;
  for (const auto& g : grasps)
    for (const Eigen::Vector2d& p : g.endpoints(k)) {
      x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y());
      x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
    }
  const int left = std::clamp(static_cast<int>(x0 - kPadPixels), 0, size.width - 1);
  const int top = std::clamp(static_cast<int>(y0 - kPadPixels), 0, size.height - 1);
  const int right = std::clamp(static_cast<int>(x1 + kPadPixels), left + 1, size.width);
  const int bottom = std::clamp(static_cast<int>(y1 + kPadPixels), top + 1, size.height);
  return {left, top, right - left, bottom - top};
}

// Layout, points.
constexpr double kTop = 30, kBottom = 30, kLeft = 10, kBarRoom = 70, kBarGap = 12, kBarWidth = 12;

}  // namespace

QualityFigureLayout quality_figure_layout(const cv::Mat& depth,
                                          const std::vector<sessions::Grasp2D>& grasps,
                                          const render::CameraIntrinsics& k,
                                          const QualityFigureOptions& o) {
  QualityFigureLayout l;
  l.crop = grasp_region(grasps, k, depth.size());
  l.width_pt = o.width_in * kPointsPerInch;
  const double panel_w = l.width_pt - kLeft - kBarRoom;
  l.scale = panel_w / l.crop.width;
  const double panel_h = l.crop.height * l.scale;
  l.panel = {kLeft, kTop, panel_w, panel_h};
  l.colorbar = {kLeft + panel_w + kBarGap, kTop, kBarWidth, panel_h};
  l.height_pt = kTop + panel_h + kBottom;
  return l;
}

void write_quality_figure(const cv::Mat& depth, const std::vector<sessions::Grasp2D>& grasps,
                          const std::vector<double>& expected, const render::CameraIntrinsics& k,
                          const sessions::Gripper& gripper, const QualityFigureOptions& o,
                          const std::filesystem::path& out) {
  if (expected.size() != grasps.size())
    throw_file_error(out, "one expected quality per grasp is needed");
  if (!o.classes.empty() && o.classes.size() != grasps.size())
    throw_file_error(out, "one class per grasp is needed for the class labels");
  if (!o.color.empty() && (o.color.type() != CV_8UC3 || o.color.size() != depth.size()))
    throw_file_error(out, "the colour image must be 8-bit BGR of the depth image's size");
  const Colormap map = Colormap::named(o.colormap);
  const QualityFigureLayout l = quality_figure_layout(depth, grasps, k, o);
  const cv::Rect& roi = l.crop;
  const Rect& panel = l.panel;
  const double scale = l.scale;
  Canvas canvas(out, l.width_pt / kPointsPerInch, l.height_pt / kPointsPerInch, o.dpi);
  cairo_t* cr = canvas.cr();

  // The depth (or colour) image, then the grasps in image pixels.
  const auto [lo, hi] = depth_range(depth);
  const Surface background = o.color.empty()
                                 ? depth_surface(depth, lo, hi, Colormap::named("gray_r"))
                                 : color_surface(o.color);
  enter_image_panel(cr, panel.x, panel.y, panel.width, panel.height, scale, roi);
  cairo_set_source_surface(cr, background.get(), 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  // Faded, so that the dark end of the colour map stands out on far depths too.
  cairo_set_source_rgba(cr, 1, 1, 1, kDepthFade);
  cairo_paint(cr);
  std::vector<std::size_t> order(grasps.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return expected[a] < expected[b]; });
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  std::vector<GlyphStroke> strokes;
  for (std::size_t i : order)
    strokes.push_back({&grasps[i], map.at(expected[i]), o.glyph.line_width / scale});
  draw_grasps(cr, strokes, k, gripper, o.glyph);
  const bool best = o.highlight_best && !grasps.empty();
  if (best) {
    cairo_set_line_width(cr, 2 * o.glyph.line_width / scale);
    set_source(cr, kBestColor);
    draw_grasp(cr, grasps[order.back()], k, gripper, o.glyph);
  }
  cairo_restore(cr);
  // Class labels in points beside each centre, over everything (text does not scale with pixels).
  if (!o.classes.empty()) {
    TextStyle label{7};
    label.v_align = VAlign::kCenter;
    for (std::size_t i : order) {
      const Eigen::Vector2d c = grasps[i].center;
      if (!roi.contains(cv::Point(static_cast<int>(c.x()), static_cast<int>(c.y())))) continue;
      canvas.draw_text(panel.x + (c.x() - roi.x) * scale + 4, panel.y + (c.y() - roi.y) * scale,
                       std::to_string(o.classes[i]), label);
    }
  }
  draw_frame(canvas, panel);
  draw_scale_bar(canvas, panel, depth, roi, scale, k);

  TextStyle title{11};
  title.v_align = VAlign::kBottom;
  canvas.draw_text(panel.x, panel.y - 8,
                   o.title.empty()
                       ? std::to_string(grasps.size()) + " grasps coloured by expected quality"
                       : o.title,
                   title);
  if (best) {
    const sessions::Grasp2D& g = grasps[order.back()];
    char caption[96];
    std::snprintf(caption, sizeof caption, "best grasp (red): depth %.3f m, E = %.3f", g.depth,
                  expected[order.back()]);
    TextStyle text{10};
    text.v_align = VAlign::kTop;
    canvas.draw_text(panel.x, panel.y + panel.height + 8, caption, text);
  }
  draw_colorbar(canvas, l.colorbar, map, 0.0, 1.0, "expected quality");
  canvas.save();
}

}  // namespace graspscope::overlays
