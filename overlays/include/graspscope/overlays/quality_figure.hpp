// Grasps on the depth image coloured by their expected quality (thesis Figures 3.4, 5.3): the
// depth in gray_r, faded, each grasp drawn as gqcnn draws it in the colour map's colour of its E,
// in ascending E so that the best lie on top, a colour bar "expected quality", and the best grasp
// highlighted and captioned with its depth and E (Figure 5.6), and a scale bar. PNG, SVG or PDF
// by extension.
#pragma once

#include <cstdint>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/export.hpp"
#include "graspscope/overlays/glyph_style.hpp"
#include "graspscope/overlays/quality_range.hpp"
#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/sessions/grasp2d.hpp"
#include "graspscope/sessions/gripper.hpp"

namespace graspscope::overlays {

struct QualityFigureOptions {
  std::string colormap = "viridis";
  QualityRange range;  // of E over the colour map
  // H x W 8-bit BGR: the grasps lie on the colour image instead of the depth (then only its size
  // and the depth's returns, for the scale bar, are used of the depth).
  cv::Mat color;
  GlyphStyle glyph;
  // One class per grasp, or empty: each grasp labelled with its class beside its centre (but
  // where color_by_class colours them by it).
  std::vector<int> classes;
  // One id per grasp, or empty: each grasp labelled with its id beside its centre ("12", or
  // "12: 3" with its class), best first, where it finds a place apart from the others (else
  // where it first fits in the panel).
  std::vector<std::uint64_t> ids;
  // Each grasp coloured by its class in classes instead of by E (as the thesis's Figure 5.3):
  // class k of class_count (0: the largest class + 1) takes the map's colour of its value
  // k / (class_count - 1), and a legend of the classes, each with its count, stands where the
  // colour bar does.
  bool color_by_class = false;
  int class_count = 0;
  std::string title;  // empty: "<N> grasps coloured by expected quality"
  bool highlight_best = true;
  double width_in = 6.4;  // the image panel and its colour bar
  // The smallest text, points; 0: the figure's own sizes. Set, no text is smaller (titles and
  // captions wrap instead of shrinking).
  double font_pt = 0;
  double dpi = 100;
};

// Panels narrower than this are not legible: a narrower page is made wider.
inline constexpr double kMinQualityPanelIn = 1.0;

// Where the figure draws, in canvas points but for the crop.
struct QualityFigureLayout {
  cv::Rect crop;     // image pixels: the grasps' jaw ends with 40 px around, within the image
  double scale = 0;  // points per image pixel
  double width_pt = 0, height_pt = 0;  // the canvas
  Rect panel;                          // the crop of the image, under the title
  Rect colorbar;                       // right of the panel, its ticks and label right of it
  Rect legend;  // color_by_class: the classes' legend right of the panel (and no colour bar)
};

// expected: the grasps' E, where the range is fitted to them (the colour bar's ticks).
GRASPSCOPE_OVERLAYS_API QualityFigureLayout
quality_figure_layout(const cv::Mat& depth, const std::vector<sessions::Grasp2D>& grasps,
                      const render::CameraIntrinsics& k, const QualityFigureOptions& options,
                      const std::vector<double>& expected = {});

// depth: H x W float32 metres (0 or NaN: no return); one E per grasp, coloured over
// options.range. The panel, the colour bar and the texts are marked on the canvas's page layout.
// Error naming out for an unknown extension, a count mismatch, a bad range, or a colour image of
// another size or type.
GRASPSCOPE_OVERLAYS_API void write_quality_figure(const cv::Mat& depth,
                                                  const std::vector<sessions::Grasp2D>& grasps,
                                                  const std::vector<double>& expected,
                                                  const render::CameraIntrinsics& k,
                                                  const sessions::Gripper& gripper,
                                                  const QualityFigureOptions& options,
                                                  const std::filesystem::path& out);

}  // namespace graspscope::overlays
