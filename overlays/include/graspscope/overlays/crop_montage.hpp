// Aligned grasp crops in a grid (thesis Figures 3.2, 5.2): each square depth crop drawn with
// nearest pixels (sharp in PNG, SVG and PDF), gray_r over one depth range for all of them with a
// colour bar in metres, the jaws drawn where the grasp puts them, captioned (grasp id, class, E)
// under a title line. PNG, SVG or PDF by extension.
#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/export.hpp"

namespace graspscope::overlays {

struct CropMontageOptions {
  int columns = 8;               // crops a row at most
  double cell_in = 128.0 / 150;  // each crop's side: 128 px at 150 dpi, 4 a pixel of 32 x 32
  double dpi = 150;              // of a PNG
  // The smallest text, points: the captions in font_pt, the title 10/8 of it; 0: the montage's
  // own sizes (captions 8 pt, the title 10 pt). Text wraps at spaces, never shrinks.
  double font_pt = 0;
  // Each crop's jaw tips in its own pixels (x right, y down, pixel centres at integers), one pair
  // per crop, drawn as a line between two jaw bars; empty: no jaws.
  std::vector<std::array<Eigen::Vector2d, 2>> jaws;
};

// Where the montage draws, in canvas points.
struct CropMontageLayout {
  double width_pt = 0, height_pt = 0;  // the canvas
  std::vector<Rect> cells;             // one per crop, row-major, options.columns a row at most
  Rect colorbar;                       // right of the grid; empty without a crop
  double depth_lo = 0, depth_hi = 1;   // metres: gray_r's ends (white, black), the bar's range
  double caption_width_pt = 0;         // the widest caption line (as given) at its size
};

GRASPSCOPE_OVERLAYS_API CropMontageLayout
crop_montage_layout(const std::vector<cv::Mat>& crops, const std::vector<std::string>& captions,
                    const std::string& title, const CropMontageOptions& options);

// crops: float32 square depth crops (metres) of one size, in gray_r from the nearest return of
// all of them (white) to the farthest (black), no return in kNoReturnColor; one caption each
// ('\n' breaks it into lines; a line too long for the cell wraps at its spaces, and a word wider
// than the cell widens the figure), under the title (wrapped to the figure's width). At most
// options.columns a row; an empty crop leaves its cell blank (a row that has fewer). Error naming
// out for an unknown extension, options that are not positive, or jaws not one pair per crop.
GRASPSCOPE_OVERLAYS_API void write_crop_montage(const std::vector<cv::Mat>& crops,
                                                const std::vector<std::string>& captions,
                                                const std::string& title,
                                                const CropMontageOptions& options,
                                                const std::filesystem::path& out);

}  // namespace graspscope::overlays
