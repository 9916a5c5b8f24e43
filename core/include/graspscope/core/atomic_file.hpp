// Atomic file writes: every output is written to a temporary file in its own folder and renamed
// into place, so a reader never sees a half-written file.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include "graspscope/core/export.hpp"

namespace graspscope {

// Writes bytes to path atomically; creates missing parent folders. Error when the folder cannot be
// made or the file not opened (a bad output path), RunError when writing or the rename fails.
GRASPSCOPE_CORE_API void write_file_atomically(const std::filesystem::path& path,
                                               std::string_view bytes);

// For libraries that write to a path themselves: write_to receives a temporary path in the same
// folder (with the same extension); on return it is renamed to path. On an exception the
// temporary file is removed and the exception propagates.
GRASPSCOPE_CORE_API void write_atomically(
    const std::filesystem::path& path,
    const std::function<void(const std::filesystem::path&)>& write_to);

// Reads a whole file; Error naming the file when it is missing, a folder or unreadable, RunError
// when reading fails part-way (an I/O error).
GRASPSCOPE_CORE_API std::string read_file(const std::filesystem::path& path);

// Error naming the path when it does not exist, is not a regular file or cannot be opened.
GRASPSCOPE_CORE_API void require_readable_file(const std::filesystem::path& path);

}  // namespace graspscope
