#include "graspscope/overlays/png_file.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "cairo_image.hpp"
#include "figure_parts.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::overlays {

void write_png(const cv::Mat& image, const std::filesystem::path& path) {
  GS_CHECK(image.type() == CV_8UC3 || image.type() == CV_8UC1, "PNG images are 8-bit BGR or grey");
  if (image.cols > kMaxImageSide || image.rows > kMaxImageSide)
    throw_file_error(path, format("cannot write a %d x %d px image: at most %d px a side",
                                  image.cols, image.rows, kMaxImageSide));
  if (image.channels() == 3) return write_surface_png(color_surface(image).get(), path);
  const Surface surface = make_surface(image.cols, image.rows);
  put_pixels(surface.get(), image.rows, image.cols, [&](int r, int c) {
    const std::uint8_t v = image.at<std::uint8_t>(r, c);
    return Rgb{v, v, v};
  });
  write_surface_png(surface.get(), path);
}

std::string png_thumbnail(const std::filesystem::path& png, int max_width) {
  require_readable_file(png);
  const Surface source(cairo_image_surface_create_from_png(png.c_str()), &cairo_surface_destroy);
  if (cairo_surface_status(source.get()) != CAIRO_STATUS_SUCCESS)
    throw_file_error(png, "is not a readable PNG image");
  const int width = cairo_image_surface_get_width(source.get());
  const int height = cairo_image_surface_get_height(source.get());
  const double scale = width > max_width ? static_cast<double>(max_width) / width : 1.0;
  const Surface thumbnail =
      make_surface(std::max(1, static_cast<int>(std::lround(width * scale))),
                   std::max(1, static_cast<int>(std::lround(height * scale))));
  const Context cr = make_context(thumbnail.get());
  cairo_set_source_rgb(cr.get(), 1, 1, 1);
  cairo_paint(cr.get());
  cairo_scale(cr.get(), scale, scale);
  cairo_set_source_surface(cr.get(), source.get(), 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr.get()), CAIRO_FILTER_GOOD);
  cairo_paint(cr.get());
  std::string bytes;
  cairo_surface_write_to_png_stream(
      thumbnail.get(),
      [](void* out, const unsigned char* data, unsigned int size) {
        static_cast<std::string*>(out)->append(reinterpret_cast<const char*>(data), size);
        return CAIRO_STATUS_SUCCESS;
      },
      &bytes);
  return bytes;
}

}  // namespace graspscope::overlays
