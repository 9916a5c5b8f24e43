// The grasp function as a figure (thesis Figure 3.5): (A) the raw E over the grid of grasp centres
// and (B) the same smoothed by the pose-uncertainty kernel, each over the faded depth, with both
// peaks marked, one colour bar "expected quality" and a scale bar. PNG, SVG or PDF by extension.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <string>

#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/export.hpp"
#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/sessions/grasp_function.hpp"

namespace graspscope::overlays {

struct GraspFunctionFigureOptions {
  std::string colormap = "viridis";  // E in [0, 1]
  double width_in = 6.4;             // both panels and the colour bar
  double dpi = 150;                  // of a PNG
  std::string title;                 // empty: "grasp function: E over C x R grasp centres"
  // For panel (B)'s caption, as the grasp function was computed (GraspFunctionOptions' sigma and
  // include_off_object): sigma in metres, and whether off-object grasps were smoothed in.
  double sigma_m = 0.005;
  bool include_off_object = true;
};

// Where the figure draws: both panels show the same crop of the image at the same scale.
struct GRASPSCOPE_OVERLAYS_API GraspFunctionFigureLayout {
  cv::Rect crop;     // image pixels: the cells with a value and half a cell around
  double scale = 0;  // points per image pixel
  double width_pt = 0, height_pt = 0;  // the canvas
  std::array<Rect, 2> panels;          // canvas points: (A) raw, (B) smoothed
  Rect colorbar;                       // right of (B), as tall
  // The canvas point (points) of image pixel (x, y) in panel 0 or 1.
  Eigen::Vector2d to_canvas(std::size_t panel, const Eigen::Vector2d& pixel) const;
};

GRASPSCOPE_OVERLAYS_API GraspFunctionFigureLayout
grasp_function_figure_layout(const cv::Mat& depth, const sessions::GraspFunction& f,
                             const GraspFunctionFigureOptions& options);

// depth: H x W float32 metres (0 or NaN: no return, drawn in kNoReturnColor); f.raw and
// f.smoothed: rows x cols float64 E (NaN: no value, left transparent), cell (r, c) a square of
// f.step pixels centred at f.cell_center(r, c), drawn at alpha 0.7. The raw peak is marked by a
// cross, the smoothed one by a circle, in both panels. k is the camera the grid was computed for
// (the grid itself is in pixels): a scale bar in (B) spans fx * L / Z pixels for L metres at Z
// the median depth shown. Error naming out for an unknown extension, a depth that is not
// float32, or grids that are not float64 of one size.
GRASPSCOPE_OVERLAYS_API void write_grasp_function_figure(const cv::Mat& depth,
                                                         const sessions::GraspFunction& f,
                                                         const render::CameraIntrinsics& k,
                                                         const GraspFunctionFigureOptions& options,
                                                         const std::filesystem::path& out);

}  // namespace graspscope::overlays
