// How a grasp glyph is drawn (gqcnn's parallel-jaw grasp: a bar for each jaw across the axis):
// its line width, a scale of the jaw bars, the line between the jaws and a centre marker.
#pragma once

namespace graspscope::overlays {

struct GlyphStyle {
  double line_width = 1.6;     // points
  double scale = 1.0;          // of the jaw bars' length (the gripper's jaw_length at 1)
  bool axis_line = true;       // the line between the jaws
  bool center_marker = false;  // a dot at the grasp centre
};

}  // namespace graspscope::overlays
