#include "graspscope/overlays/png_file.hpp"

#include <cairo.h>

#include <cstdint>
#include <memory>

#include "cairo_png.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::overlays {

void write_png(const cv::Mat& image, const std::filesystem::path& path) {
  GS_CHECK(image.type() == CV_8UC3 || image.type() == CV_8UC1, "PNG images are 8-bit BGR or grey");
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.cols, image.rows);
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> owner(surface,
                                                                           cairo_surface_destroy);
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int r = 0; r < image.rows; ++r) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + r * stride);
    for (int c = 0; c < image.cols; ++c) {
      std::uint32_t red, green, blue;
      if (image.channels() == 3) {
        const cv::Vec3b bgr = image.at<cv::Vec3b>(r, c);
        blue = bgr[0], green = bgr[1], red = bgr[2];
      } else {
        red = green = blue = image.at<std::uint8_t>(r, c);
      }
      row[c] = red << 16 | green << 8 | blue;
    }
  }
  cairo_surface_mark_dirty(surface);
  write_surface_png(surface, path);
}

}  // namespace graspscope::overlays
