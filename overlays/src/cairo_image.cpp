#include "cairo_image.hpp"

#include <string>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::overlays {

void write_surface_png(cairo_surface_t* surface, const std::filesystem::path& path) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    const cairo_status_t status = cairo_surface_write_to_png(surface, tmp.string().c_str());
    if (status != CAIRO_STATUS_SUCCESS)
      throw_file_error(path, std::string("cannot write PNG: ") + cairo_status_to_string(status));
  });
}

}  // namespace graspscope::overlays
