// Values of many items per group as a strip plot over box plots: a batch's best expected quality
// per scorer across objects. Each group a box (median, quartiles, whiskers at 1.5 IQR as
// matplotlib's boxplot) behind its points, spread sideways by a fixed sequence (the same input
// gives the same bytes) and coloured by value; group names under the axis, wrapped or turned
// upright when long, and each group's count above it. PNG, SVG or PDF by extension.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/export.hpp"

namespace graspscope::overlays {

struct StripGroup {
  std::string name;            // e.g. the scorer: the x tick label
  std::vector<double> values;  // one per item, finite; may be empty ("n = 0", nothing drawn)
};

struct StripFigure {
  std::vector<StripGroup> groups;  // left to right
  std::string y_label = "best expected quality E";
  std::string title;  // none when empty
  // The y axis (widened to values outside it); points coloured by colormap from y_min to y_max.
  double y_min = 0, y_max = 1;
  std::string colormap = "viridis";
  // 0: 1.3 in plus 0.6 in a group, 3.2 in at least; up to 1 in a group (12 in all) where that
  // keeps long names across the axis, rather than upright.
  double width_in = 0;
  double height_in = 3;
  double dpi = 150;
};

// Where the figure draws, in canvas points.
struct StripFigureLayout {
  double width_pt = 0, height_pt = 0;  // the canvas
  Rect plot;                           // the axes' plot area
  Rect y_label;  // its text, left of the tick labels (shrunk, then elided, to the plot's height)
  double y_lo = 0, y_hi = 0;    // its y limits: [y_min, y_max] and the values, padded
  std::vector<double> group_x;  // each group's centre
  double box_half_width = 0;    // a box spans group_x -/+ this; the points a little less
  // One per group: the box of its name's text under the axis (upright names: their extent),
  // and of its count ("n = 12") between the title and the plot.
  std::vector<Rect> names, counts;
  bool upright_names = false;  // names turned to read upwards, as they did not fit across
};

// Error naming out as write_strip_figure's (but for the colour map).
GRASPSCOPE_OVERLAYS_API StripFigureLayout strip_figure_layout(const StripFigure& figure,
                                                              const std::filesystem::path& out);

// Error naming out without groups or without any value, for a value or a y limit that is not
// finite, y_min >= y_max, a size that is not positive (width_in may be 0), a width leaving a group
// less than 24 pt, an unknown colour map, or an extension other than .png, .svg and .pdf.
GRASPSCOPE_OVERLAYS_API void write_strip_figure(const StripFigure& figure,
                                                const std::filesystem::path& out);

}  // namespace graspscope::overlays
