// A parallel-jaw grasp as gqcnn draws it: a line between the jaws and a bar for each jaw across
// the axis (jaw_length long at the grasp depth), stroked in the current source; image pixels.
#pragma once

#include <cairo.h>

#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/sessions/grasp2d.hpp"
#include "graspscope/sessions/gripper.hpp"

namespace graspscope::overlays {

void draw_grasp(cairo_t* cr, const sessions::Grasp2D& grasp, const render::CameraIntrinsics& k,
                const sessions::Gripper& gripper);

// A glyph as draw_grasp draws it, horizontal, 12 units long with 7-unit jaw bars, about (x, y) in
// the current units: a legend's sample.
void draw_legend_glyph(cairo_t* cr, double x, double y);

}  // namespace graspscope::overlays
