#include "grasp_glyph.hpp"

namespace graspscope::overlays {

void draw_grasp(cairo_t* cr, const sessions::Grasp2D& g, const render::CameraIntrinsics& k,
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
  cairo_stroke(cr);
  if (style.center_marker) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, g.center.x(), g.center.y(), 1.2 * cairo_get_line_width(cr), 0, 6.283185307179586);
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
