#include <algorithm>
#include <vector>

#include "chart.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::overlays {

void stack_vertically(std::span<Axes* const> panels, Rect area, double gap_pt,
                      std::span<const double> weights) {
  if (panels.empty()) return;
  GS_CHECK(weights.empty() || weights.size() == panels.size(), "one weight per panel");
  std::vector<double> w(panels.size(), 1.0);
  if (!weights.empty()) w.assign(weights.begin(), weights.end());
  double total = 0;
  for (double x : w) total += x;
  const double gaps = gap_pt * (panels.size() - 1.0);
  double y = area.y;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const double height = (area.height - gaps) * w[i] / total;
    panels[i]->set_min_margins({});
    panels[i]->set_frame({area.x, y, area.width, height});
    y += height + gap_pt;
  }
  // The margins depend a little on the plot heights (the number of y ticks), so settle them in
  // a few passes; they only grow, so every panel keeps the room its labels need.
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<Margins> margins;
    double left = 0, right = 0, vertical = 0;
    for (Axes* panel : panels) {
      margins.push_back(panel->required_margins());
      left = std::max(left, margins.back().left);
      right = std::max(right, margins.back().right);
      vertical += margins.back().top + margins.back().bottom;
    }
    const double plots = std::max(area.height - gaps - vertical, 1.0);
    y = area.y;
    for (std::size_t i = 0; i < panels.size(); ++i) {
      const double height = margins[i].top + plots * w[i] / total + margins[i].bottom;
      panels[i]->set_frame({area.x, y, area.width, height});
      panels[i]->set_min_margins({left, right, margins[i].top, margins[i].bottom});
      y += height + gap_pt;
    }
  }
}

}  // namespace graspscope::overlays
