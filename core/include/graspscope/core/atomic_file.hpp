// Atomic file writes: every output is written to a temporary file in its own folder and renamed
// into place, so a reader never sees a half-written file.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "graspscope/core/export.hpp"

namespace graspscope {

// Creates folder and its parents. Error when it exists and is not a folder, RunError naming it
// when it cannot be made (read-only, /proc, a full disk).
GRASPSCOPE_CORE_API void create_output_folder(const std::filesystem::path& folder);

// Writes bytes to path atomically; creates missing parent folders (create_output_folder). Error
// when path is empty or is something an output must not replace (a folder, a device, a FIFO, a
// socket); RunError when the file cannot be opened or written or the rename fails.
GRASPSCOPE_CORE_API void write_file_atomically(const std::filesystem::path& path,
                                               std::string_view bytes);

// For libraries that write to a path themselves: write_to receives a temporary path in the same
// folder (with the same extension); on return it is renamed to path. On an exception the
// temporary file is removed and the exception propagates.
GRASPSCOPE_CORE_API void write_atomically(
    const std::filesystem::path& path,
    const std::function<void(const std::filesystem::path&)>& write_to);

// Files that appear together or not at all (label shards written into a user's dataset): each is
// written to the hidden path stage() gives beside it, and commit() moves them all into place at
// the end. Destroyed without commit() (an exception part-way, a full disk), it removes what it
// staged, so the folder is as it was.
class GRASPSCOPE_CORE_API StagedFiles {
 public:
  StagedFiles() = default;
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  ~StagedFiles();
  // Where to write path's content (creating path's folder). Error as write_atomically for a path
  // an output must not replace.
  std::filesystem::path stage(const std::filesystem::path& path);
  // RunError naming a file that cannot be moved into place.
  void commit();

 private:
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> staged_;  // staged, final
};

// Removes from folder the temporary files (".NAME.tmpPID_N.EXT") of writers whose process is gone:
// a run that was killed part-way.
GRASPSCOPE_CORE_API void remove_stale_temporaries(const std::filesystem::path& folder);

// Reads a whole file; Error naming the file when it is missing, a folder or unreadable, RunError
// when reading fails part-way (an I/O error).
GRASPSCOPE_CORE_API std::string read_file(const std::filesystem::path& path);

// Error naming the path when it does not exist, is not a regular file or cannot be opened.
GRASPSCOPE_CORE_API void require_readable_file(const std::filesystem::path& path);

}  // namespace graspscope
