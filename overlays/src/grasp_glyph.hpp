// A parallel-jaw grasp as gqcnn draws it: a line between the jaws and a bar for each jaw across
// the axis (jaw_length long at the grasp depth), stroked in the current source; image pixels.
#pragma once

#include <cairo.h>

#include <vector>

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

// A glyph as draw_grasp draws it, horizontal, 12 units long with 7-unit jaw bars, about (x, y) in
// the current units: a legend's sample.
void draw_legend_glyph(cairo_t* cr, double x, double y);

}  // namespace graspscope::overlays
