// Short labels beside grasps (their ids, their classes) on an image panel: each put in the first
// of a few places around its grasp's centre that lies in the panel and meets no label put
// before it, so that labels of crowded grasps stay readable where they can.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "graspscope/overlays/canvas.hpp"

namespace graspscope::overlays {

struct GraspLabel {
  Eigen::Vector2d at;  // the grasp's centre, canvas points
  std::string text;
};

// Draws labels in order (the first placed first: put the most important first) within panel,
// `within` text of style's size. A label with no free place is drawn where it first fits in the
// panel when crowded_too, else left out; one whose centre lies outside the panel is left out.
// Returns how many were drawn (null canvas: how many would be, drawing nothing).
std::size_t draw_grasp_labels(Canvas* canvas, const Rect& panel,
                              const std::vector<GraspLabel>& labels, TextStyle style,
                              bool crowded_too);

}  // namespace graspscope::overlays
