// Guards the importer against files whose headers claim more elements than the file can hold
// (a PLY "element vertex 1000000000" in 200 bytes), which would otherwise exhaust memory.
#pragma once

#include <filesystem>
#include <string>

#include "graspscope/render/export.hpp"

namespace graspscope::render {

// ".PLY" -> ".ply": mesh formats are chosen by extension, whatever its case.
std::string lowercase_extension(const std::filesystem::path& path);

// Throws graspscope::Error naming the file when a PLY or OFF header (known by the file's first
// bytes) or a binary STL header (known by its extension) claims more than the file size allows;
// does nothing for other formats.
GRASPSCOPE_RENDER_INTERNAL void check_mesh_header(const std::filesystem::path& path);

}  // namespace graspscope::render
