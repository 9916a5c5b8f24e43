// How a figure is drawn, whatever its kind: its size on the paper, its smallest text, its DPI and
// colour map, and the options of the kinds that have them; one for `run`, `demo` and
// `graspscope figure`.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/overlays/glyph_style.hpp"
#include "graspscope/overlays/quality_range.hpp"

namespace graspscope::exporting {

struct FigureStyle {
  std::string colormap = "viridis";
  double dpi = 150;
  // W or W,H inches: as wide as W, narrower when it would be taller than H; empty: the figure's
  // own size. The figures lay their text out in points, so the size is found by measuring their
  // layouts (overlays::fit_to_size), without drawing.
  std::vector<double> size;
  // The smallest text, points; 0: the figure's own sizes (overlays::kPaperFontPt where a size
  // is asked).
  double font_pt = 0;
  // The grasps figure: its glyphs, each grasp's class beside it, the colour image behind.
  overlays::GlyphStyle glyph;
  bool class_labels = false;
  bool on_color = false;
  // grasps, cem, compare (and seeds): E's range over the colour map (--vmin/--vmax, or fitted to
  // the E drawn), and each grasp's id beside it.
  overlays::QualityRange range;
  bool ids = false;
  // grasps: the CEM iteration drawn (0: the seeds); empty: the last.
  std::optional<std::size_t> iteration;
  // The section figure: the grid row, or column, it cuts the grasp function along (-1: the row
  // through the smoothed peak).
  int section_row = -1, section_column = -1;
};

}  // namespace graspscope::exporting
