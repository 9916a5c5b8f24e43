// Checks on a figure's layout as its layout function measures it: named boxes that must not meet
// and must lie on the page.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "graspscope/overlays/canvas.hpp"

namespace graspscope::overlays::testing {

using NamedBoxes = std::vector<std::pair<std::string, Rect>>;

inline bool meet(const Rect& a, const Rect& b) {
  return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
}

// Every box with an area lies inside the page, and no two of them meet.
inline void expect_apart_on_page(const NamedBoxes& boxes, double width_pt, double height_pt,
                                 const std::string& what) {
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const auto& [name, r] = boxes[i];
    if (r.width <= 0 || r.height <= 0) continue;
    EXPECT_TRUE(r.x >= 0 && r.y >= 0 && r.x + r.width <= width_pt && r.y + r.height <= height_pt)
        << what << ": " << name << " (" << r.x << ", " << r.y << ", " << r.width << " x "
        << r.height << ") leaves the " << width_pt << " x " << height_pt << " pt page";
    for (std::size_t j = i + 1; j < boxes.size(); ++j) {
      const auto& [other, q] = boxes[j];
      if (q.width <= 0 || q.height <= 0) continue;
      EXPECT_FALSE(meet(r, q)) << what << ": " << name << " meets " << other;
    }
  }
}

}  // namespace graspscope::overlays::testing
