// Cairo image surfaces: owning handles, filling pixels from a colour function, depth images as
// surfaces, and writing a surface as PNG atomically with errors that name the file.
#pragma once

#include <cairo.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <utility>

#include "graspscope/overlays/colormap.hpp"

namespace graspscope::overlays {

// Sets the top-left rows x cols pixels of an RGB24 surface to color_at(row, col) -> Rgb.
template <typename ColorAt>
void put_pixels(cairo_surface_t* surface, int rows, int cols, ColorAt color_at) {
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int r = 0; r < rows; ++r) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + r * stride);
    for (int c = 0; c < cols; ++c) {
      const Rgb color = color_at(r, c);
      row[c] = std::uint32_t{color.r} << 16 | std::uint32_t{color.g} << 8 | color.b;
    }
  }
  cairo_surface_mark_dirty(surface);
}

void write_surface_png(cairo_surface_t* surface, const std::filesystem::path& path);

using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using Context = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;
inline constexpr int kMaxImageSide = 32767;   // cairo's image surfaces
Surface make_surface(int width, int height);  // RGB24; Error beyond kMaxImageSide
Context make_context(cairo_surface_t* surface);

void set_source(cairo_t* cr, Rgb color);

// Saves cr's state, clips to the panel at (x, y) of width x height and maps the image pixels of
// roi onto it at scale; cairo_restore(cr) leaves the panel.
void enter_image_panel(cairo_t* cr, double x, double y, double width, double height, double scale,
                       const cv::Rect& roi);

// The range of the returns (depth > 0), widened to at least 1 mm; (0, 1) without returns.
std::pair<double, double> depth_range(const cv::Mat& depth);
// depth: H x W float32 metres, mapped lo -> 0, hi -> 1; no return in kNoReturnColor.
Surface depth_surface(const cv::Mat& depth, double lo, double hi, const Colormap& map);

// image: H x W 8-bit BGR.
Surface color_surface(const cv::Mat& image);

// Figures that draw over the depth fade it towards white by this share, so that the grasps stand
// out (quality_figure paints white over it; the others fade the pixels once, as faded() does).
constexpr double kDepthFade = 0.45;
Rgb faded(Rgb c);
// The depth in gray_r over its depth_range (of the whole image), no return in kNoReturnColor,
// faded: for the pixels of crop only, the part of the image a panel shows.
struct FadedDepth {
  Surface surface{nullptr, cairo_surface_destroy};
  cv::Rect crop;
};
FadedDepth faded_depth(const cv::Mat& depth, const cv::Rect& crop);
// Paints it where the current units are image pixels with pixel centres at integers, each pixel
// a square (nearest neighbour), edge pixels extended.
void paint_faded_depth(cairo_t* cr, const FadedDepth& background);
// Whether the crop of depth holds a pixel without a return (0 or NaN).
bool has_no_return(const cv::Mat& depth, const cv::Rect& crop);

}  // namespace graspscope::overlays
