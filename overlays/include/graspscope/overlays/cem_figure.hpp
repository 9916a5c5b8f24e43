// CEM snapshot figures (thesis Figures 5.4-5.8): every candidate of every iteration as a grasp
// glyph over the faded depth, coloured by its E on one shared scale, elites and the outliers the
// guard dropped marked, the final grasp highlighted; one run as a grid, or runs side by side.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <string>
#include <vector>

#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/export.hpp"
#include "graspscope/overlays/quality_range.hpp"
#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/sessions/cem.hpp"
#include "graspscope/sessions/gripper.hpp"

namespace graspscope::overlays {

// Panels narrower than this are not legible: at a page width, rows of panels wrap before.
inline constexpr double kMinCemPanelIn = 1.0;

struct CemFigureOptions {
  std::string colormap = "viridis";  // E in range (0 to 1 by default)
  QualityRange range;
  double panel_width_in = 3.0;  // each snapshot panel, where width_in is 0
  // The page's width, inches; 0: panels panel_width_in wide. Set, the panels share it, as many
  // in a row (up to four, or a run's panels in the comparison) as stay kMinCemPanelIn wide or
  // wider; the others wrap into rows. Only a page that cannot hold one panel is wider.
  double width_in = 0;
  // The page's height it should not pass, inches; 0: none. Where wrapped rows would be taller,
  // the panels stay in a row, narrower.
  double height_in = 0;
  // The smallest text, points; 0: the figure's own sizes (9 pt, titles 11 pt, shrunk to 6 pt
  // where they would not fit). Set, no text is smaller: titles and captions wrap instead.
  double font_pt = 0;
  // Each candidate's id beside it, in the panels where it finds a place apart from the others
  // (best first); the legend says how many were left out.
  bool ids = false;
  double dpi = 150;  // of a PNG
  // Empty: "CEM: the seeds and N iterations, coloured by expected quality" (the grid) or
  // "NAME vs NAME through the CEM, coloured by expected quality" (the comparison).
  std::string title;
};

// Where a CEM figure draws. Every panel shows the same crop of the image at the same scale.
struct GRASPSCOPE_OVERLAYS_API CemFigureLayout {
  // Image pixels: where the glyphs of all iterations (and runs) lie, padded by 20 px and widened
  // to an aspect of at least 0.6, within the image.
  cv::Rect crop;
  double scale = 0;                    // points per image pixel
  double width_pt = 0, height_pt = 0;  // the canvas
  int columns = 0;                     // panels in a row of the page
  // The comparison: the panels of a run (its iterations, then the final grasp; the most
  // iterations of any run plus one); the grid: the iterations.
  std::size_t run_panels = 0;
  // Canvas points. The grid: one per iteration. The comparison: run_panels per run, run after
  // run (a run's panels wrap into rows of columns, a run starts a row); a run with fewer
  // iterations leaves the cells between its last iteration and its final grasp empty.
  std::vector<Rect> panels;
  Rect colorbar;  // right of the panels, as tall as they are together
  Rect legend;    // under the panels
  // The canvas point (points) of image pixel (x, y) in panel `panel`.
  Eigen::Vector2d to_canvas(std::size_t panel, const Eigen::Vector2d& pixel) const;
};

// The layouts the writers below use, for callers that place things on them (and for tests).
GRASPSCOPE_OVERLAYS_API CemFigureLayout cem_figure_layout(const cv::Mat& depth,
                                                          const sessions::CemResult& cem,
                                                          const render::CameraIntrinsics& k,
                                                          const sessions::Gripper& gripper,
                                                          const CemFigureOptions& options);
// names: the runs' (the title, which wraps, names them); empty: "run 1", "run 2", ...
GRASPSCOPE_OVERLAYS_API CemFigureLayout
cem_comparison_layout(const cv::Mat& depth, const std::vector<const sessions::CemResult*>& runs,
                      const render::CameraIntrinsics& k, const sessions::Gripper& gripper,
                      const CemFigureOptions& options, const std::vector<std::string>& names = {});

// The snapshot grid of one run: a panel per iteration (index 0 the seeds), at most four in a row,
// titled "(A) seeds: 200 candidates, best E 0.43"; candidates in ascending E (the best on top),
// elites thicker with a black outline, outliers with a red cross; cem.best() in red in the last
// panel, captioned with its depth and E, and a scale bar there for all the panels; one colour bar
// "expected quality" over options.range; a legend, wrapped to the page. Panels, colour bar and
// legend are marked on the canvas's page layout.
// depth: H x W float32 metres (0 or NaN: no return). PNG, SVG or PDF by out's extension. Error
// naming out for an unknown extension, a depth that is not float32, or a run without iterations.
GRASPSCOPE_OVERLAYS_API void write_cem_figure(const cv::Mat& depth, const sessions::CemResult& cem,
                                              const render::CameraIntrinsics& k,
                                              const sessions::Gripper& gripper,
                                              const CemFigureOptions& options,
                                              const std::filesystem::path& out);

// Runs of the CEM on one scene (e.g. two scorers) side by side: a row per run labelled by its
// name, a column per iteration and a last column with the run's final grasp in red; one crop,
// one colour scale and one scale bar (in the last panel) for all. Error naming out as above, and
// when names and runs differ in number, are empty, or a run is null.
GRASPSCOPE_OVERLAYS_API void write_cem_comparison_figure(
    const cv::Mat& depth, const std::vector<std::string>& names,
    const std::vector<const sessions::CemResult*>& runs, const render::CameraIntrinsics& k,
    const sessions::Gripper& gripper, const CemFigureOptions& options,
    const std::filesystem::path& out);

}  // namespace graspscope::overlays
