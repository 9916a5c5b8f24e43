// NPZ archives, as numpy.savez_compressed writes and numpy.load reads them: a zip (minizip, zlib
// deflate) of NAME.npy members. Written with fixed member dates, so the same arrays give the
// same bytes.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "graspscope/core/export.hpp"
#include "graspscope/core/npy.hpp"

namespace graspscope {

using NpzEntries = std::vector<std::pair<std::string, NpyArray>>;  // name (without .npy), array

// Atomically; compressed = deflate (savez_compressed), else stored (savez). RunError naming the
// file when minizip cannot write a member or finish the archive.
GRASPSCOPE_CORE_API void write_npz(const std::filesystem::path& path, const NpzEntries& entries,
                                   bool compressed = true);

// Error naming the file (and the member) when it is not a zip, a member is not a valid NPY, or a
// member's size does not match its header.
GRASPSCOPE_CORE_API NpzEntries read_npz(const std::filesystem::path& path);

}  // namespace graspscope
