// Fitting a figure to a size asked in inches: the figure's page is measured from its layout at a
// size knob (its width, a panel's or a crop cell's), so that the knob is searched without drawing.
#pragma once

#include <functional>
#include <span>

#include "graspscope/overlays/export.hpp"

namespace graspscope::overlays {

// A paper's widths, inches: one column of a two-column page, and the whole text width.
inline constexpr double kColumnWidthIn = 3.5;
inline constexpr double kTextWidthIn = 7.0;
// The smallest text of a figure drawn at a paper's size, points (the journals' minimum is 6).
inline constexpr double kPaperFontPt = 7.0;

struct PageSize {  // points
  double width_pt = 0, height_pt = 0;
};

// The page a figure's layout gives at knob inches: e.g. {l.width_pt, l.height_pt} of
// sampling_figure_layout() with options.width_in = knob.
using MeasurePage = std::function<PageSize(double knob)>;

// size: W or W,H inches. The knob of the largest page found, in PNG pixels at dpi, that is as wide
// as W (to 0.2 % over at most and 0.5 % under where the search gets there), and narrower where it
// would be taller than H; knob: the figure's own, where the search starts. Error "size: ..." for a
// size that is not one or two positive numbers, or where no knob fits (the text and margins, in
// points whatever the knob, are larger than the size).
GRASPSCOPE_OVERLAYS_API double fit_to_size(const MeasurePage& measure, double knob,
                                           std::span<const double> size, double dpi);

}  // namespace graspscope::overlays
