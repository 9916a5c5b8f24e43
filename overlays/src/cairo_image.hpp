// Cairo image surfaces: filling pixels from a colour function, and writing a surface as PNG
// atomically with errors that name the file.
#pragma once

#include <cairo.h>

#include <cstdint>
#include <filesystem>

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

}  // namespace graspscope::overlays
