// The PNG compressors on one figure's scanlines, for bench/cem_figure.sh: the IDAT of a PNG the
// toolkit wrote, inflated back to its filtered scanlines by zlib, then compressed REPEATS times
// each by graspscope's run_deflate, libdeflate at level 2 and zlib at its default level (what
// cairo's own PNG writer uses), each checked to inflate back to the same scanlines.
//   bench_png_deflate FIGURE.png REPEATS
// Prints a line per compressor: "NAME median_ms=... bytes=..." and the scanlines' size.
#include <libdeflate.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "graspscope/core/heap_policy.hpp"
#include "run_deflate.hpp"

using Clock = std::chrono::steady_clock;
using Bytes = std::vector<unsigned char>;

namespace {

std::uint32_t be32(const unsigned char* p) {
  return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}

// The PNG's filtered scanlines: its IDAT chunks joined and inflated.
Bytes scanlines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const Bytes png((std::istreambuf_iterator<char>(in)), {});
  if (png.size() < 33) throw std::runtime_error(path + ": not a PNG");
  Bytes idat;
  const std::uint32_t width = be32(&png[16]), height = be32(&png[20]);
  for (std::size_t i = 8; i + 12 <= png.size();) {
    const std::uint32_t n = be32(&png[i]);
    if (std::string(png.begin() + i + 4, png.begin() + i + 8) == "IDAT")
      idat.insert(idat.end(), png.begin() + i + 8, png.begin() + i + 8 + n);
    i += 12 + n;
  }
  Bytes raw(static_cast<std::size_t>(height) * (3 * width + 1));
  uLongf size = raw.size();
  if (uncompress(raw.data(), &size, idat.data(), idat.size()) != Z_OK || size != raw.size())
    throw std::runtime_error(path + ": its IDAT does not inflate to RGB scanlines");
  return raw;
}

// The median of repeats timings of squeeze(), after checking its output inflates back to raw.
void time_compressor(const char* name, const Bytes& raw, int repeats,
                     const std::function<Bytes()>& squeeze) {
  Bytes out = squeeze();
  Bytes back(raw.size());
  uLongf size = back.size();
  if (uncompress(back.data(), &size, out.data(), out.size()) != Z_OK || back != raw) {
    std::fprintf(stderr, "%s: its stream does not inflate to the scanlines\n", name);
    std::exit(1);
  }
  std::vector<double> ms;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    out = squeeze();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  std::printf("%s median_ms=%.2f bytes=%zu\n", name, ms[ms.size() / 2], out.size());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: bench_png_deflate FIGURE.png REPEATS\n");
    return 2;
  }
  graspscope::keep_large_buffers_in_heap();  // as the figure canvas does
  const Bytes raw = scanlines(argv[1]);
  const int repeats = std::max(1, std::atoi(argv[2]));
  std::printf("scanlines bytes=%zu\n", raw.size());
  time_compressor("run_deflate", raw, repeats, [&] {
    const std::string z = graspscope::overlays::run_deflate(raw.data(), raw.size());
    return Bytes(z.begin(), z.end());
  });
  libdeflate_compressor* level2 = libdeflate_alloc_compressor(2);
  time_compressor("libdeflate_level_2", raw, repeats, [&] {
    Bytes out(libdeflate_zlib_compress_bound(level2, raw.size()));
    out.resize(libdeflate_zlib_compress(level2, raw.data(), raw.size(), out.data(), out.size()));
    return out;
  });
  libdeflate_free_compressor(level2);
  time_compressor("zlib_default", raw, repeats, [&] {
    Bytes out(compressBound(raw.size()));
    uLongf size = out.size();
    compress2(out.data(), &size, raw.data(), raw.size(), Z_DEFAULT_COMPRESSION);
    out.resize(size);
    return out;
  });
}
