// Writes a cairo image surface as PNG, atomically, with errors that name the file.
#pragma once

#include <cairo.h>

#include <filesystem>

namespace graspscope::overlays {

void write_surface_png(cairo_surface_t* surface, const std::filesystem::path& path);

}  // namespace graspscope::overlays
