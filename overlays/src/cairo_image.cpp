#include "cairo_image.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::overlays {

Surface make_surface(int width, int height) {
  return Surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height),
                 cairo_surface_destroy);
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
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    const cairo_status_t status = cairo_surface_write_to_png(surface, tmp.string().c_str());
    if (status != CAIRO_STATUS_SUCCESS)
      throw_file_error(path, std::string("cannot write PNG: ") + cairo_status_to_string(status));
  });
}

}  // namespace graspscope::overlays
