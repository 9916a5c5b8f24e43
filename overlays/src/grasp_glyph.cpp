#include "grasp_glyph.hpp"

#include <numbers>

#include "cairo_image.hpp"

namespace graspscope::overlays {
namespace {

// The glyph's lines as sub-paths of the current path.
void add_grasp_path(cairo_t* cr, const sessions::Grasp2D& g, const render::CameraIntrinsics& k,
                    const sessions::Gripper& gripper, const GlyphStyle& style) {
  const auto [p1, p2] = g.endpoints(k);
  const Eigen::Vector2d across(-g.axis().y(), g.axis().x());
  sessions::Grasp2D jaw = g;
  jaw.width = gripper.jaw_length;
  const double half_bar = style.scale * jaw.width_px(k) / 2;
  if (style.axis_line) {
    cairo_move_to(cr, p1.x(), p1.y());
    cairo_line_to(cr, p2.x(), p2.y());
  }
  for (const Eigen::Vector2d& p : {p1, p2}) {
    cairo_move_to(cr, p.x() - half_bar * across.x(), p.y() - half_bar * across.y());
    cairo_line_to(cr, p.x() + half_bar * across.x(), p.y() + half_bar * across.y());
  }
}

void add_center_marker(cairo_t* cr, const sessions::Grasp2D& g, double line_width) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, g.center.x(), g.center.y(), 1.2 * line_width, 0, 2 * std::numbers::pi);
}

bool same_pen(const GlyphStroke& a, const GlyphStroke& b) {
  return a.color == b.color && a.line_width == b.line_width;
}

}  // namespace

void draw_grasp(cairo_t* cr, const sessions::Grasp2D& g, const render::CameraIntrinsics& k,
                const sessions::Gripper& gripper, const GlyphStyle& style) {
  add_grasp_path(cr, g, k, gripper, style);
  cairo_stroke(cr);
  if (style.center_marker) {
    add_center_marker(cr, g, cairo_get_line_width(cr));
    cairo_fill(cr);
  }
}

void draw_grasps(cairo_t* cr, const std::vector<GlyphStroke>& strokes,
                 const render::CameraIntrinsics& k, const sessions::Gripper& gripper,
                 const GlyphStyle& style) {
  for (std::size_t begin = 0, end = 0; begin < strokes.size(); begin = end) {
    const GlyphStroke& pen = strokes[begin];
    for (end = begin; end < strokes.size() && same_pen(strokes[end], pen); ++end)
      add_grasp_path(cr, *strokes[end].grasp, k, gripper, style);
    set_source(cr, pen.color);
    cairo_set_line_width(cr, pen.line_width);
    cairo_stroke(cr);
    if (!style.center_marker) continue;
    for (std::size_t i = begin; i < end; ++i)
      add_center_marker(cr, *strokes[i].grasp, pen.line_width);
    cairo_fill(cr);
  }
}

void draw_legend_glyph(cairo_t* cr, double x, double y) {
  cairo_move_to(cr, x - 6, y);
  cairo_line_to(cr, x + 6, y);
  for (double end : {x - 6, x + 6}) {
    cairo_move_to(cr, end, y - 3.5);
    cairo_line_to(cr, end, y + 3.5);
  }
  cairo_stroke(cr);
}

}  // namespace graspscope::overlays
