// The grasp function along one line of its grid (thesis Figure 3.5): the raw and the smoothed E
// of the cells of one grid row (or column) as two curves over the image position, with both
// peaks and the smoothing kernel drawn. PNG, SVG or PDF by extension.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/export.hpp"
#include "graspscope/sessions/grasp_function.hpp"

namespace graspscope::overlays {

// One line of the grid: a row (image x varies) or a column (image y varies).
struct CrossSectionLine {
  bool along_row = true;
  int index = -1;  // the grid row (or column); -1: the one through the smoothed peak
};

struct CrossSection {
  CrossSectionLine line;              // index resolved
  double across = 0;                  // image pixel of the line: its y (a row) or x (a column)
  std::vector<double> position;       // image pixels along it: each cell centre's x (row) or y
  std::vector<double> raw, smoothed;  // the grids' values there, NaN where none
};

// f's cells along line. Error naming the grid's size for an index outside it, or a grid with no
// cell (a line through the smoothed peak with no smoothed value).
GRASPSCOPE_OVERLAYS_API CrossSection cross_section(const sessions::GraspFunction& f,
                                                   const CrossSectionLine& line);

struct CrossSectionFigureOptions {
  CrossSectionLine line;
  double width_in = 6.4;     // the page; its height half the width, or what the text needs
  double dpi = 150;          // of a PNG
  double font_pt = 0;        // the smallest text (the title's size), points; 0: the own sizes
  std::string e_name = "E";  // what the grid's E is: "nominal E", "network E" (the y label)
  double sigma_m = 0.005;    // the kernel's sigma in metres, as the grasp function was smoothed
};

struct CrossSectionFigureLayout {
  double width_pt = 0, height_pt = 0;
  CrossSection section;
  Rect plot;                                      // the plot area, canvas points
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;  // its limits: image pixels, E
};

GRASPSCOPE_OVERLAYS_API CrossSectionFigureLayout cross_section_figure_layout(
    const sessions::GraspFunction& f, const CrossSectionFigureOptions& options);

// The raw E (dots at the cells, a thin line through them) and the smoothed E (a thick line) of
// the cells along the line, NaN cells breaking them; dashed lines at the raw and the smoothed
// peak where they lie on it; the kernel (a Gaussian of f.sigma_px pixels) dotted, centred at the
// smoothed peak's cell on the line and scaled to the raw curve's top. x in image pixels, the
// label saying how many a centimetre is at the grasp depth; y E from 0. Error naming out for an
// unknown extension, a line outside the grid, or a page that is not positive.
GRASPSCOPE_OVERLAYS_API void write_cross_section_figure(const sessions::GraspFunction& f,
                                                        const CrossSectionFigureOptions& options,
                                                        const std::filesystem::path& out);

}  // namespace graspscope::overlays
