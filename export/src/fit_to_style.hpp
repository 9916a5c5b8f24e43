// A figure's size knob fitted to a FigureStyle's paper size, for every export writer of figures.
#pragma once

#include "graspscope/export/figure_style.hpp"
#include "graspscope/overlays/figure_size.hpp"

namespace graspscope::exporting {

// Sets knob, a size in inches of the figure's options (its width, one panel's or a crop cell's),
// so that the figure fits style.size, measuring the page its layout_of() gives at each knob tried:
// nothing is drawn until the figure is, once, at the knob found. Without a size, the knob stays.
template <typename LayoutOf>
void fit_to_style(double& knob, const LayoutOf& layout_of, const FigureStyle& style) {
  if (style.size.empty()) return;
  knob = overlays::fit_to_size(
      [&](double k) {
        knob = k;
        const auto l = layout_of();
        return overlays::PageSize{l.width_pt, l.height_pt};
      },
      knob, style.size, style.dpi);
}

}  // namespace graspscope::exporting
