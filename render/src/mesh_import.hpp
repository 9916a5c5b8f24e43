// The importer (assimp) runs on hostile bytes: it runs in a child process, reads only regular
// files beside the mesh, and is given a time limit, so that a crash, a hang or a read outside the
// mesh's folder in third-party parsing code becomes bad input, not the caller's fate.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <vector>

#include "graspscope/render/export.hpp"

namespace graspscope::render {

// The corners of every triangle of the file (three per triangle, the file's order, transforms
// applied). Error naming path when the importer refuses the file, crashes on it, does not finish
// within time_limit seconds, or gives non-finite vertices or missing vertex indices. Messages
// quote no file content. Secondary files (glTF buffers) are read only when they are regular files
// in the mesh's folder or below it; material libraries (.mtl) are never read.
GRASPSCOPE_RENDER_INTERNAL std::vector<Eigen::Vector3d> import_triangle_corners(
    const std::filesystem::path& path, double time_limit);

}  // namespace graspscope::render
