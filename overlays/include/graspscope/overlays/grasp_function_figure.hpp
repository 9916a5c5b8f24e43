// The grasp function as a figure (thesis Figures 3.4, 3.5): (A) the raw E over the grid of grasp
// centres and (B) the same smoothed by the pose-uncertainty kernel, each blended with the depth
// so that the objects show through, with both peaks (and the scorer's best grasp) marked, one
// colour bar and a scale bar. PNG, SVG or PDF by extension.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/export.hpp"
#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/sessions/grasp_function.hpp"

namespace graspscope::overlays {

// A grasp marked in both panels beside the peaks: the scorer's choice, whose E is another
// scorer's than the grid's (the robust metric's where the grid holds the nominal one).
struct MarkedGrasp {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // image pixels
  std::string label;  // its legend entry, e.g. "CEM best: robust E 0.49"
};

struct GraspFunctionFigureOptions {
  std::string colormap = "viridis";  // E in [0, 1]
  double width_in = 6.4;             // the page; wider only where the text needs more
  double dpi = 150;                  // of a PNG
  int columns = 2;                   // panels a row: 2 (side by side) or 1 (one above the other)
  // The smallest text, points: every size scaled from the figure's own (9 pt the smallest, 11 pt
  // the title); 0: its own sizes. Text wraps rather than shrinks.
  double font_pt = 0;
  std::string title;  // empty: "grasp function: <e_name> over C x R grasp centres"
  // What the grid's E is, for the title, the colour bar and the legend: "nominal E" where the
  // analytic metric scored each centre without uncertainty, "network E" for a network.
  std::string e_name = "E";
  // For the captions, as the grasp function was computed (GraspFunctionOptions' sigma and
  // include_off_object): sigma in metres, and whether off-object grasps were smoothed in.
  double sigma_m = 0.005;
  bool include_off_object = true;
  std::optional<MarkedGrasp> best;
};

// Where the figure draws: both panels show the same crop of the image at the same scale, side by
// side or one above the other, each as wide as its title at least (the page widens for them).
struct GRASPSCOPE_OVERLAYS_API GraspFunctionFigureLayout {
  cv::Rect crop;     // image pixels: the cells with a value and half a cell around
  double scale = 0;  // points per image pixel
  double width_pt = 0, height_pt = 0;  // the canvas
  int columns = 2;                     // panels a row, as the options ask
  std::array<Rect, 2> panels;          // canvas points: (A) raw, (B) smoothed
  Rect colorbar;                       // right of the panels, as tall as they are together
  Rect legend;                         // under the panels
  // The canvas point (points) of image pixel (x, y) in panel 0 or 1.
  Eigen::Vector2d to_canvas(std::size_t panel, const Eigen::Vector2d& pixel) const;
};

GRASPSCOPE_OVERLAYS_API GraspFunctionFigureLayout
grasp_function_figure_layout(const cv::Mat& depth, const sessions::GraspFunction& f,
                             const GraspFunctionFigureOptions& options);

// The share of the heat colour in a panel's pixel; the depth shade has the rest.
inline constexpr double kGraspFunctionHeatShare = 0.6;
// A return nearer than the panels' farthest (the table) by more than this, metres, is on an
// object: the figure outlines the objects.
inline constexpr double kGraspFunctionOutlineStep = 0.003;

// depth: H x W float32 metres (0 or NaN: no return, shaded in kNoReturnColor); f.raw and
// f.smoothed: rows x cols float64 E (NaN: no value), cell (r, c) centred at f.cell_center(r, c).
// Each image pixel (x, y) of a panel takes cell (r, c) = (floor((y - origin.y) / step + 0.5),
// floor((x - origin.x) / step + 0.5)) and shows, per channel and rounded,
//   kGraspFunctionHeatShare * map(E) + (1 - kGraspFunctionHeatShare) * shade,
// shade = gray_r((d - lo) / (hi - lo)) with lo and hi the nearest and farthest return in the
// panels' crop; the shade alone outside the grid and where E is NaN; and white where a pixel on
// an object (a return nearer than hi - kGraspFunctionOutlineStep) and one off it are 4-neighbours,
// which outlines the objects two pixels wide. The raw peak is marked by a
// cross, the smoothed one by a circle, options.best by a diamond, in both panels. k is the camera
// the grid was computed for (the grid itself is in pixels): a scale bar in (B) spans fx * L / Z
// pixels for L metres at Z the median depth shown. Error naming out for an unknown extension, a
// depth that is not float32, or grids that are not float64 of one size.
GRASPSCOPE_OVERLAYS_API void write_grasp_function_figure(const cv::Mat& depth,
                                                         const sessions::GraspFunction& f,
                                                         const render::CameraIntrinsics& k,
                                                         const GraspFunctionFigureOptions& options,
                                                         const std::filesystem::path& out);

}  // namespace graspscope::overlays
