// Aligned grasp crops in a grid (thesis Figure 5.2): each square depth crop drawn with nearest
// pixels (sharp in PNG, SVG and PDF), gray_r over its own depth range, captioned (grasp id,
// class, E) under a title line. PNG, SVG or PDF by extension.
#pragma once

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
};

// Where the montage draws, in canvas points.
struct CropMontageLayout {
  double width_pt = 0, height_pt = 0;  // the canvas
  std::vector<Rect> cells;             // one per crop, row-major, options.columns a row at most
};

GRASPSCOPE_OVERLAYS_API CropMontageLayout
crop_montage_layout(const std::vector<cv::Mat>& crops, const std::vector<std::string>& captions,
                    const std::string& title, const CropMontageOptions& options);

// crops: float32 square depth crops (metres) of one size, one caption each in 8 pt ('\n' breaks
// it into lines; a line too long for the cell is set smaller, to 6.5 pt, then wrapped at its
// spaces), under the title (10 pt, to 8 pt to fit the grid's width; the figure widens beyond).
// At most options.columns a row; an empty crop leaves its cell blank (a row that has fewer).
// Error naming out for an unknown extension or options that are not positive.
GRASPSCOPE_OVERLAYS_API void write_crop_montage(const std::vector<cv::Mat>& crops,
                                                const std::vector<std::string>& captions,
                                                const std::string& title,
                                                const CropMontageOptions& options,
                                                const std::filesystem::path& out);

}  // namespace graspscope::overlays
