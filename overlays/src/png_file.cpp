#include "graspscope/overlays/png_file.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "cairo_image.hpp"
#include "figure_parts.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "png_encoder.hpp"

namespace graspscope::overlays {

std::string png_bytes(const cv::Mat& image) {
  GS_CHECK(image.type() == CV_8UC3 || image.type() == CV_8UC1, "PNG images are 8-bit BGR or grey");
  if (image.cols > kMaxImageSide || image.rows > kMaxImageSide)
    throw Error(format("cannot encode a %d x %d px image as PNG: at most %d px a side", image.cols,
                       image.rows, kMaxImageSide));
  if (image.channels() == 3) return encode_png(color_surface(image).get(), 0);
  const Surface surface = make_surface(image.cols, image.rows);
  put_pixels(surface.get(), image.rows, image.cols, [&](int r, int c) {
    const std::uint8_t v = image.at<std::uint8_t>(r, c);
    return Rgb{v, v, v};
  });
  return encode_png(surface.get(), 0);
}

void write_png(const cv::Mat& image, const std::filesystem::path& path) {
  if (image.cols > kMaxImageSide || image.rows > kMaxImageSide)
    throw_file_error(path, format("cannot write a %d x %d px image: at most %d px a side",
                                  image.cols, image.rows, kMaxImageSide));
  write_file_atomically(path, png_bytes(image));
}

namespace {

// source drawn at scale onto a new white surface of its scaled size.
Surface scaled(cairo_surface_t* source, double scale, cairo_filter_t filter) {
  const int width = cairo_image_surface_get_width(source);
  const int height = cairo_image_surface_get_height(source);
  Surface out = make_surface(std::max(1, static_cast<int>(std::lround(width * scale))),
                             std::max(1, static_cast<int>(std::lround(height * scale))));
  const Context cr = make_context(out.get());
  cairo_set_source_rgb(cr.get(), 1, 1, 1);
  cairo_paint(cr.get());
  cairo_scale(cr.get(), scale, scale);
  cairo_set_source_surface(cr.get(), source, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr.get()), filter);
  cairo_paint(cr.get());
  return out;
}

}  // namespace

std::string png_thumbnail(const std::filesystem::path& png, int max_width) {
  require_readable_file(png);
  Surface image(cairo_image_surface_create_from_png(png.c_str()), &cairo_surface_destroy);
  if (cairo_surface_status(image.get()) != CAIRO_STATUS_SUCCESS)
    throw_file_error(png, "is not a readable PNG image");
  // Halvings, each a bilinear average of 2 x 2 pixels, then one bilinear step to the width: as
  // smooth as cairo's box filter at a fraction of its time.
  while (cairo_image_surface_get_width(image.get()) >= 2 * max_width)
    image = scaled(image.get(), 0.5, CAIRO_FILTER_BILINEAR);
  const int width = cairo_image_surface_get_width(image.get());
  if (width > max_width)
    image = scaled(image.get(), static_cast<double>(max_width) / width, CAIRO_FILTER_BILINEAR);
  return encode_png(image.get(), 0);
}

}  // namespace graspscope::overlays
