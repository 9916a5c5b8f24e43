// The stages of the antipodal sampler as one figure (thesis Figure 5.1): (A) the edge map,
// (B) the edge points with their normals, (C) the candidate grasps over the depth image, each
// panel showing the region the edges cover; a scale bar in (C). PNG, SVG or PDF by extension.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <vector>

#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/export.hpp"
#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/sessions/antipodal_sampler.hpp"
#include "graspscope/sessions/gripper.hpp"

namespace graspscope::overlays {

struct SamplingFigureOptions {
  double width_in = 7.5;  // the page; wider only where the panels' titles need more
  double dpi = 150;       // of a PNG
  int columns = 3;        // panels a row: 3 (side by side), 2 or 1
  double font_pt = 0;     // every text's size, points; 0: the figure's own (9 pt)
};

// Where the figure draws: the three panels show the same crop of the image at the same scale.
struct GRASPSCOPE_OVERLAYS_API SamplingFigureLayout {
  // Image pixels: the edges' bounding box with 25 px around it, square where the image allows,
  // at least 120 px a side; the whole image without edges.
  cv::Rect crop;
  double scale = 0;                    // points per image pixel
  double width_pt = 0, height_pt = 0;  // the canvas
  int columns = 3;                     // panels a row, as the options ask
  std::array<Rect, 3> panels;          // canvas points: (A) edges, (B) normals, (C) grasps
  Rect legend;                         // under the panels; empty without a legend
  // The canvas point (points) of image pixel (x, y) in panel 0, 1 or 2.
  Eigen::Vector2d to_canvas(std::size_t panel, const Eigen::Vector2d& pixel) const;
};

// in_collision: one flag per grasp, or empty (then whether a grasp collides is not shown).
GRASPSCOPE_OVERLAYS_API SamplingFigureLayout
sampling_figure_layout(const cv::Mat& depth, const sessions::AntipodalSample& sample,
                       const std::vector<bool>& in_collision, const SamplingFigureOptions& options);

// depth: H x W float32 metres (0 or NaN: no return). (A) the edge pixels in white on black;
// (B) at most about 300 edge points with their normals (6 px long, pointing off the object)
// over the depth in gray_r; (C) the grasps over the depth as gqcnn draws them: free ones green
// on top of those in collision in red, with a legend counting both, or all orange without
// in_collision. Error naming out for an unknown extension, a depth that is not float32, a
// width or font size that is not positive, or in_collision flags that do not match the grasps.
// Where the page is too narrow for the panels and their titles, the figure is wider than asked.
GRASPSCOPE_OVERLAYS_API void write_sampling_figure(const cv::Mat& depth,
                                                   const sessions::AntipodalSample& sample,
                                                   const std::vector<bool>& in_collision,
                                                   const render::CameraIntrinsics& k,
                                                   const sessions::Gripper& gripper,
                                                   const SamplingFigureOptions& options,
                                                   const std::filesystem::path& out);

}  // namespace graspscope::overlays
