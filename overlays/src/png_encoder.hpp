// PNG files of cairo image surfaces, compressed by run_deflate: cairo's own writer goes through
// zlib at its default level, which made PNG encoding most of a figure's time (35 ms of a 2000 x
// 500 CEM grid). RGB, 8 bits, the Up filter; the DPI is recorded in a pHYs chunk; CRCs by
// libdeflate. The same pixels give the same bytes.
#pragma once

#include <cairo.h>

#include <string>

namespace graspscope::overlays {

// surface: an RGB24 or opaque ARGB32 image surface; dpi <= 0 leaves pHYs out.
std::string encode_png(cairo_surface_t* surface, double dpi);

}  // namespace graspscope::overlays
