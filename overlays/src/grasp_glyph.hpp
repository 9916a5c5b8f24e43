// A parallel-jaw grasp as gqcnn draws it: a line between the jaws and a bar for each jaw across
// the axis (jaw_length long at the grasp depth), stroked in the current source; image pixels.
#pragma once

#include <cairo.h>

#include <vector>

#include "cairo_image.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "graspscope/overlays/glyph_style.hpp"
#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/sessions/grasp2d.hpp"
#include "graspscope/sessions/gripper.hpp"

namespace graspscope::overlays {

// The line width is the caller's (cairo's current one); style's axis line, bar scale and centre
// marker apply.
void draw_grasp(cairo_t* cr, const sessions::Grasp2D& grasp, const render::CameraIntrinsics& k,
                const sessions::Gripper& gripper, const GlyphStyle& style = {});

// One grasp of many to draw in order: its colour and line width (current units).
struct GlyphStroke {
  const sessions::Grasp2D* grasp = nullptr;
  Rgb color;
  double line_width = 1.0;
};

// The strokes in order, as draw_grasp draws each. Strokes next to each other in the order with
// one colour and width are one path, stroked (and their centre markers filled) at once: the same
// picture in far fewer cairo operations, which cost more than the pixels of small glyphs.
void draw_grasps(cairo_t* cr, const std::vector<GlyphStroke>& strokes,
                 const render::CameraIntrinsics& k, const sessions::Gripper& gripper,
                 const GlyphStyle& style = {});

// The highlight of a best grasp, seen on every colour map the figures offer (tested): a red core
// in a white ring in a black one, each ring a quarter of line_width. stroke() adds the path and
// strokes it (as draw_grasp does), in the current units; it is called once per ring.
inline constexpr Rgb kHighlightColor{228, 26, 28};
inline constexpr Rgb kHighlightRings[2]{{0, 0, 0}, {255, 255, 255}};  // outer, inner
template <typename Stroke>
void draw_highlight(cairo_t* cr, const Stroke& stroke, double line_width) {
  const double ring = line_width / 4;
  for (int i = 0; i < 3; ++i) {
    set_source(cr, i < 2 ? kHighlightRings[i] : kHighlightColor);
    cairo_set_line_width(cr, line_width + (2 - i) * 2 * ring);
    stroke();
  }
}

// A glyph as draw_grasp draws it, horizontal, 12 units long with 7-unit jaw bars, about (x, y) in
// the current units: a legend's sample.
void draw_legend_glyph(cairo_t* cr, double x, double y);

}  // namespace graspscope::overlays
