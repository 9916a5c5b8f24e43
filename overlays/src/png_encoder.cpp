#include "png_encoder.hpp"

#include <libdeflate.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "graspscope/core/error.hpp"

namespace graspscope::overlays {
namespace {

// libdeflate's level 2: as small as zlib's default on figures, at a third of zlib level 1's time.
constexpr int kDeflateLevel = 2;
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
  const std::size_t line = 3 * static_cast<std::size_t>(width);
  const std::size_t raw_size = static_cast<std::size_t>(height) * (line + 1);
  const std::unique_ptr<unsigned char[]> raw(new unsigned char[raw_size]);  // no zeroing
  std::vector<unsigned char> current(line), above(line, 0);
  for (int y = 0; y < height; ++y) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(pixels + static_cast<std::size_t>(y) * stride);
    for (int x = 0; x < width; ++x) {
      current[3 * x] = static_cast<unsigned char>(row[x] >> 16);
      current[3 * x + 1] = static_cast<unsigned char>(row[x] >> 8);
      current[3 * x + 2] = static_cast<unsigned char>(row[x]);
    }
    unsigned char* out = raw.get() + static_cast<std::size_t>(y) * (line + 1);
    out[0] = 2;
    for (std::size_t i = 0; i < line; ++i) out[1 + i] = current[i] - above[i];
    current.swap(above);
  }
  std::unique_ptr<libdeflate_compressor, decltype(&libdeflate_free_compressor)> compressor(
      libdeflate_alloc_compressor(kDeflateLevel), libdeflate_free_compressor);
  GS_CHECK(compressor != nullptr, "libdeflate compressor");
  const std::size_t bound = libdeflate_zlib_compress_bound(compressor.get(), raw_size);
  const std::unique_ptr<unsigned char[]> idat(new unsigned char[bound]);
  const std::size_t idat_size =
      libdeflate_zlib_compress(compressor.get(), raw.get(), raw_size, idat.get(), bound);
  GS_CHECK(idat_size > 0, "the bound holds the compressed image");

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
  append_chunk(png, "IDAT", idat.get(), idat_size);
  append_chunk(png, "IEND", nullptr, 0);
  return png;
}

}  // namespace graspscope::overlays
