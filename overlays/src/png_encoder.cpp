#include "png_encoder.hpp"

#include <libdeflate.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "graspscope/core/error.hpp"
#include "run_deflate.hpp"

namespace graspscope::overlays {
namespace {

static_assert(std::endian::native == std::endian::little, "cairo's pixels are B, G, R in memory");

constexpr double kMetresPerInch = 0.0254;

void append_be32(std::string& out, std::uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) out += static_cast<char>((value >> shift) & 0xFF);
}

void append_chunk(std::string& out, const char* type, const unsigned char* data, std::size_t size) {
  append_be32(out, static_cast<std::uint32_t>(size));
  const std::size_t start = out.size();
  out.append(type, 4);
  out.append(reinterpret_cast<const char*>(data), size);
  append_be32(out, libdeflate_crc32(0, out.data() + start, size + 4));
}

}  // namespace

std::string encode_png(cairo_surface_t* surface, double dpi) {
  cairo_surface_flush(surface);
  const cairo_format_t format = cairo_image_surface_get_format(surface);
  GS_CHECK(format == CAIRO_FORMAT_RGB24 || format == CAIRO_FORMAT_ARGB32, "an RGB image surface");
  const int width = cairo_image_surface_get_width(surface);
  const int height = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const unsigned char* pixels = cairo_image_surface_get_data(surface);

  // Filtered scanlines: a filter byte (2, Up: each byte less the one above it), then R, G, B.
  // The pixels less those above them first, byte by byte, then their bytes put in order (two
  // loops the compiler vectorises).
  const std::size_t line = 3 * static_cast<std::size_t>(width) + 1;
  const std::size_t raw_size = static_cast<std::size_t>(height) * line;
  const std::unique_ptr<unsigned char[]> raw(new unsigned char[raw_size]);  // no zeroing
  const std::size_t row_bytes = 4 * static_cast<std::size_t>(width);
  const std::vector<unsigned char> zeros(row_bytes, 0);
  std::vector<unsigned char> difference(row_bytes);
  for (int y = 0; y < height; ++y) {
    const unsigned char* row = pixels + static_cast<std::size_t>(y) * stride;
    const unsigned char* above = y == 0 ? zeros.data() : row - stride;
    for (std::size_t i = 0; i < row_bytes; ++i) difference[i] = row[i] - above[i];
    unsigned char* out = raw.get() + static_cast<std::size_t>(y) * line;
    *out++ = 2;
    for (int x = 0; x < width; ++x) {  // B, G, R, unused in memory
      out[3 * x] = difference[4 * x + 2];
      out[3 * x + 1] = difference[4 * x + 1];
      out[3 * x + 2] = difference[4 * x];
    }
  }
  const std::string idat = run_deflate(raw.get(), raw_size);

  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string header;
  append_be32(header, static_cast<std::uint32_t>(width));
  append_be32(header, static_cast<std::uint32_t>(height));
  header += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bits, RGB, deflate, adaptive, no interlace
  append_chunk(png, "IHDR", reinterpret_cast<const unsigned char*>(header.data()), header.size());
  if (dpi > 0) {
    std::string phys;
    const auto per_metre = static_cast<std::uint32_t>(std::lround(dpi / kMetresPerInch));
    append_be32(phys, per_metre);
    append_be32(phys, per_metre);
    phys += '\x01';  // unit: metre
    append_chunk(png, "pHYs", reinterpret_cast<const unsigned char*>(phys.data()), phys.size());
  }
  append_chunk(png, "IDAT", reinterpret_cast<const unsigned char*>(idat.data()), idat.size());
  append_chunk(png, "IEND", nullptr, 0);
  return png;
}

}  // namespace graspscope::overlays
