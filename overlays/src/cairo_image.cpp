#include "cairo_image.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <string>

#include "figure_parts.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "png_encoder.hpp"

namespace graspscope::overlays {

Surface make_surface(int width, int height) {
  Surface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height),
                  cairo_surface_destroy);
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw Error(format("cannot make a %d x %d px image: %s (at most %d px a side)", width, height,
                       cairo_status_to_string(cairo_surface_status(surface.get())), kMaxImageSide));
  return surface;
}

Context make_context(cairo_surface_t* surface) {
  return Context(cairo_create(surface), cairo_destroy);
}

void enter_image_panel(cairo_t* cr, double x, double y, double width, double height, double scale,
                       const cv::Rect& roi) {
  cairo_save(cr);
  cairo_rectangle(cr, x, y, width, height);
  cairo_clip(cr);
  cairo_translate(cr, x, y);
  cairo_scale(cr, scale, scale);
  cairo_translate(cr, -roi.x, -roi.y);
}

void set_source(cairo_t* cr, Rgb c) {
  cairo_set_source_rgb(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0);
}

std::pair<double, double> depth_range(const cv::Mat& depth) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) {
      const float d = depth.at<float>(r, c);
      if (d > 0) {
        lo = std::min<double>(lo, d);
        hi = std::max<double>(hi, d);
      }
    }
  }
  if (!std::isfinite(lo)) return {0.0, 1.0};
  return {lo, std::max(hi, lo + 1e-3)};
}

Surface depth_surface(const cv::Mat& depth, double lo, double hi, const Colormap& map) {
  Surface surface = make_surface(depth.cols, depth.rows);
  put_pixels(surface.get(), depth.rows, depth.cols, [&](int r, int c) {
    const float d = depth.at<float>(r, c);
    return d > 0 ? map.at((d - lo) / (hi - lo)) : kNoReturnColor;
  });
  return surface;
}

void write_surface_png(cairo_surface_t* surface, const std::filesystem::path& path) {
  write_file_atomically(path, encode_png(surface, 0));
}

Surface color_surface(const cv::Mat& image) {
  Surface surface = make_surface(image.cols, image.rows);
  put_pixels(surface.get(), image.rows, image.cols, [&](int r, int c) {
    const auto& bgr = image.at<cv::Vec3b>(r, c);
    return Rgb{bgr[2], bgr[1], bgr[0]};
  });
  return surface;
}

Rgb faded(Rgb c) {
  auto f = [](std::uint8_t v) {
    return static_cast<std::uint8_t>(std::lround((1 - kDepthFade) * v + kDepthFade * 255));
  };
  return {f(c.r), f(c.g), f(c.b)};
}

FadedDepth faded_depth(const cv::Mat& depth, const cv::Rect& crop) {
  const auto [lo, hi] = depth_range(depth);
  // gray_r's 256 entries faded once, indexed as Colormap::at indexes them: per pixel, the lookup
  // and the rounding would cost more than the rest of the figure's pixels.
  const Colormap gray = Colormap::named("gray_r");
  std::array<Rgb, 256> lut;
  for (int i = 0; i < 256; ++i) lut[i] = faded(gray.at((i + 0.5) / 256));
  const Rgb none = faded(kNoReturnColor);
  FadedDepth background{make_surface(crop.width, crop.height), crop};
  put_pixels(background.surface.get(), crop.height, crop.width,
             [&, lo = lo, hi = hi](int r, int c) {
               const float d = depth.at<float>(crop.y + r, crop.x + c);
               if (!(d > 0)) return none;
               const double t = std::clamp((d - lo) / (hi - lo), 0.0, 1.0);
               return lut[std::min(static_cast<int>(t * 256.0), 255)];
             });
  return background;
}

void paint_faded_depth(cairo_t* cr, const FadedDepth& background) {
  cairo_set_source_surface(cr, background.surface.get(), background.crop.x - 0.5,
                           background.crop.y - 0.5);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_pattern_set_extend(cairo_get_source(cr), CAIRO_EXTEND_PAD);
  cairo_paint(cr);
}

bool has_no_return(const cv::Mat& depth, const cv::Rect& crop) {
  for (int r = crop.y; r < crop.y + crop.height; ++r)
    for (int c = crop.x; c < crop.x + crop.width; ++c)
      if (!(depth.at<float>(r, c) > 0)) return true;
  return false;
}

}  // namespace graspscope::overlays
