#include "grasp_labels.hpp"

#include <array>

namespace graspscope::overlays {
namespace {

bool meet(const Rect& a, const Rect& b) {
  return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
}

bool inside(const Rect& r, const Rect& panel) {
  return r.x >= panel.x && r.y >= panel.y && r.x + r.width <= panel.x + panel.width &&
         r.y + r.height <= panel.y + panel.height;
}

}  // namespace

std::size_t draw_grasp_labels(Canvas* canvas, const Rect& panel,
                              const std::vector<GraspLabel>& labels, TextStyle style,
                              bool crowded_too) {
  style.h_align = HAlign::kLeft;
  style.v_align = VAlign::kTop;
  style.within = true;
  const double pad = 0.3 * style.size_pt;  // from the centre to the label
  std::vector<Rect> taken;
  for (const GraspLabel& label : labels) {
    const Eigen::Vector2d& c = label.at;
    if (!(c.x() >= panel.x && c.x() <= panel.x + panel.width && c.y() >= panel.y &&
          c.y() <= panel.y + panel.height))
      continue;
    const TextSize size = measure_text(label.text, style);
    const double w = size.width, h = size.height();
    // Right, left, above, below, then the four corners; then the same twice as far.
    const std::array<Eigen::Vector2d, 8> offsets{{{pad, -h / 2},
                                                  {-pad - w, -h / 2},
                                                  {-w / 2, -pad - h},
                                                  {-w / 2, pad},
                                                  {pad, -pad - h},
                                                  {-pad - w, -pad - h},
                                                  {pad, pad},
                                                  {-pad - w, pad}}};
    const Rect* first_inside = nullptr;
    Rect chosen, fallback;
    bool found = false;
    for (double reach : {1.0, 3.0}) {
      for (const Eigen::Vector2d& o : offsets) {
        const Eigen::Vector2d shift = o + (reach - 1) * pad * o.normalized();
        const Rect r{c.x() + shift.x(), c.y() + shift.y(), w, h};
        if (!inside(r, panel)) continue;
        if (first_inside == nullptr) fallback = r, first_inside = &fallback;
        bool free = true;
        for (const Rect& t : taken) free = free && !meet(r, t);
        if (free) {
          chosen = r, found = true;
          break;
        }
      }
      if (found) break;
    }
    if (!found) {
      if (!crowded_too || first_inside == nullptr) continue;
      chosen = fallback;
    }
    taken.push_back(chosen);
    if (canvas != nullptr) canvas->draw_text(chosen.x, chosen.y, label.text, style);
  }
  return taken.size();
}

}  // namespace graspscope::overlays
