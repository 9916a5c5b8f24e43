// The final grasps of a batch in a grid: one row per object, one column per scorer, each cell the
// depth image (gray_r, faded, as the quality figure draws it) cropped around that item's best
// grasp, the grasp drawn as gqcnn draws it in the colour map's colour of its E and captioned
// "E 0.54, class 3"; object names at the left, scorer names on top (wrapped, shrunk or elided to
// their room), one colour bar "expected quality"; a cell without an item an empty frame saying
// why. PNG, SVG or PDF by extension.
#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/export.hpp"
#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/sessions/grasp2d.hpp"
#include "graspscope/sessions/gripper.hpp"

namespace graspscope::overlays {

struct GraspGridCell {
  // H x W float32 metres (0 or NaN: no return); empty for a cell without an item.
  cv::Mat depth;
  render::CameraIntrinsics intrinsics;
  sessions::Grasp2D grasp;  // the item's best, in the depth image's pixels
  double expected = 0;      // its E, in [0, 1]
  int quality_class = -1;   // its class in the caption; negative: none
  // Said in an empty cell: "failed", "missing"; empty there: "missing". Unused beside a depth.
  std::string note;
};

struct GraspGridFigure {
  std::vector<std::string> rows;     // object names, top to bottom
  std::vector<std::string> columns;  // scorer names, left to right
  std::vector<GraspGridCell> cells;  // rows x columns, row-major
  sessions::Gripper gripper;         // for the glyphs' jaws
  std::string colormap = "viridis";
  double cell_in = 1.4;  // each crop's side
  double dpi = 150;
  std::string title;  // none when empty
};

// Where the figure draws, in canvas points.
struct GraspGridLayout {
  double width_pt = 0, height_pt = 0;  // the canvas
  Rect title;                          // empty without a title
  std::vector<Rect> cells;             // row-major, as the figure's cells
  std::vector<Rect> captions;          // under each cell with an item; empty for the others
  std::vector<Rect> row_labels, column_labels;  // the names' text
  Rect colorbar;                                // the bar itself
  Rect colorbar_labels;  // right of it: its ticks, their labels and its label
};

// Error naming out as write_grasp_grid_figure's (but for the extension and the colour map).
GRASPSCOPE_OVERLAYS_API GraspGridLayout grasp_grid_layout(const GraspGridFigure& figure,
                                                          const std::filesystem::path& out);

// Every cell's crop is a square of one side in image pixels (3 grasp openings, as the widest
// grasp needs), centred on the grasp and moved inside its image; so that cells of one camera show
// one scale. Error naming out without rows or columns, for a cell count other than rows x
// columns, a depth that is not float32 with one channel, an E that is not in [0, 1], a grasp
// without a finite centre and angle and a positive depth, a size or DPI that is not positive, an
// unknown colour map, or an extension other than .png, .svg and .pdf.
GRASPSCOPE_OVERLAYS_API void write_grasp_grid_figure(const GraspGridFigure& figure,
                                                     const std::filesystem::path& out);

}  // namespace graspscope::overlays
