#include "graspscope/overlays/png_file.hpp"

#include <cairo.h>

#include <cstdint>

#include "cairo_image.hpp"
#include "figure_parts.hpp"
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

}  // namespace graspscope::overlays
