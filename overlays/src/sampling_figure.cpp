#include "graspscope/overlays/sampling_figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "cairo_image.hpp"
#include "grasp_glyph.hpp"
#include "graspscope/overlays/colormap.hpp"

namespace graspscope::overlays {
namespace {

constexpr double kTitleHeight = 30;
constexpr double kMargin = 12;
constexpr Rgb kEdgeColor{255, 255, 255};
constexpr Rgb kNormalColor{31, 119, 180};
constexpr Rgb kGraspColor{230, 85, 13};
constexpr Rgb kFreeColor{44, 160, 44};
constexpr Rgb kCollisionColor{214, 39, 40};

// The image region the figure shows: the edges' bounding box with a margin, at least 160 pixels.
cv::Rect region_of_interest(const cv::Mat& depth, const sessions::AntipodalSample& sample) {
  if (sample.edges.empty()) return {0, 0, depth.cols, depth.rows};
  double x0 = depth.cols, y0 = depth.rows, x1 = 0, y1 = 0;
  for (const auto& e : sample.edges) {
    x0 = std::min(x0, e.pixel.x()), y0 = std::min(y0, e.pixel.y());
    x1 = std::max(x1, e.pixel.x()), y1 = std::max(y1, e.pixel.y());
  }
  const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  const double half = std::max({(x1 - x0) / 2 + 25, (y1 - y0) / 2 + 25, 60.0});
  const int left = std::clamp(static_cast<int>(cx - half), 0, depth.cols - 1);
  const int top = std::clamp(static_cast<int>(cy - half), 0, depth.rows - 1);
  return {left, top, std::min(static_cast<int>(2 * half), depth.cols - left),
          std::min(static_cast<int>(2 * half), depth.rows - top)};
}

}  // namespace

void write_sampling_figure(const cv::Mat& depth, const sessions::AntipodalSample& sample,
                           const std::vector<bool>& in_collision, const render::CameraIntrinsics& k,
                           const sessions::Gripper& gripper, const std::filesystem::path& png) {
  const cv::Rect roi = region_of_interest(depth, sample);
  const double scale = std::max(1.0, 360.0 / std::max(roi.width, roi.height));  // panels ~360 px
  const double panel_w = roi.width * scale, panel_h = roi.height * scale;
  const int width = static_cast<int>(3 * panel_w + 4 * kMargin);
  const int height = static_cast<int>(panel_h + kTitleHeight + 2 * kMargin);
  const Surface surface = make_surface(width, height);
  const Context owner = make_context(surface.get());
  cairo_t* cr = owner.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  const auto [lo, hi] = depth_range(depth);
  const Surface background = depth_surface(depth, lo, hi, Colormap::named("gray_r"));
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 14);

  const std::size_t collisions =
      static_cast<std::size_t>(std::count(in_collision.begin(), in_collision.end(), true));
  const std::string grasps_title =
      in_collision.empty()
          ? "(C) " + std::to_string(sample.grasps.size()) + " antipodal grasps"
          : "(C) grasps: " + std::to_string(sample.grasps.size() - collisions) + " free (green), " +
                std::to_string(collisions) + " in collision (red)";
  const std::string titles[3] = {
      "(A) edges: " + std::to_string(sample.diagnostics.edge_pixels) + " pixels",
      "(B) edge points and normals", grasps_title};
  for (int panel = 0; panel < 3; ++panel) {
    const double x = kMargin + panel * (panel_w + kMargin), y = kMargin + kTitleHeight;
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x, kMargin + 16);
    cairo_show_text(cr, titles[panel].c_str());

    enter_image_panel(cr, x, y, panel_w, panel_h, scale, roi);  // image pixels of the region
    if (panel == 0) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_paint(cr);
      set_source(cr, kEdgeColor);
      for (const auto& e : sample.edges)
        cairo_rectangle(cr, e.pixel.x() - 0.5, e.pixel.y() - 0.5, 2, 2);
      cairo_fill(cr);
    } else {
      cairo_set_source_surface(cr, background.get(), 0, 0);
      cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
      cairo_paint(cr);
      cairo_set_line_width(cr, 1.5 / scale);
    }
    if (panel == 1) {
      // At most about 300 normals, evenly spread, so that each stays readable.
      const std::size_t stride = std::max<std::size_t>(1, sample.edges.size() / 300);
      set_source(cr, kNormalColor);
      for (std::size_t i = 0; i < sample.edges.size(); i += stride) {
        const auto& e = sample.edges[i];
        cairo_arc(cr, e.pixel.x(), e.pixel.y(), 1.2, 0, 2 * M_PI);
        cairo_fill(cr);
        cairo_move_to(cr, e.pixel.x(), e.pixel.y());
        cairo_line_to(cr, e.pixel.x() + 6 * e.normal.x(), e.pixel.y() + 6 * e.normal.y());
        cairo_stroke(cr);
      }
    }
    if (panel == 2) {
      // Free grasps drawn last, so that they lie on top.
      for (const bool colliding : {true, false}) {
        for (std::size_t i = 0; i < sample.grasps.size(); ++i) {
          const bool known = i < in_collision.size();
          if (known && in_collision[i] != colliding) continue;
          if (!known && colliding) continue;
          set_source(cr, !known ? kGraspColor : colliding ? kCollisionColor : kFreeColor);
          draw_grasp(cr, sample.grasps[i], k, gripper);
        }
      }
    }
    cairo_restore(cr);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    cairo_set_line_width(cr, 1);
    cairo_rectangle(cr, x + 0.5, y + 0.5, panel_w - 1, panel_h - 1);
    cairo_stroke(cr);
  }
  cairo_surface_flush(surface.get());
  write_surface_png(surface.get(), png);
}

}  // namespace graspscope::overlays
