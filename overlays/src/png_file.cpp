#include "graspscope/overlays/png_file.hpp"

#include <cairo.h>

#include <cstdint>
#include <memory>

#include "cairo_image.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::overlays {

void write_png(const cv::Mat& image, const std::filesystem::path& path) {
  GS_CHECK(image.type() == CV_8UC3 || image.type() == CV_8UC1, "PNG images are 8-bit BGR or grey");
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.cols, image.rows);
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> owner(surface,
                                                                           cairo_surface_destroy);
  put_pixels(surface, image.rows, image.cols, [&](int r, int c) {
    if (image.channels() == 1) {
      const std::uint8_t v = image.at<std::uint8_t>(r, c);
      return Rgb{v, v, v};
    }
    const cv::Vec3b bgr = image.at<cv::Vec3b>(r, c);
    return Rgb{bgr[2], bgr[1], bgr[0]};
  });
  write_surface_png(surface, path);
}

}  // namespace graspscope::overlays
