// Shared by the fuzz targets: each target hands its bytes to one reader and lets only
// graspscope::Error (bad input, refused) pass; any other exception, a crash, a hang or a
// sanitizer report is a finding. The readers that take paths read a scratch file of this process.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "graspscope/core/error.hpp"

namespace graspscope::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A scratch folder of this process, removed at exit; the file is rewritten on every call.
inline std::filesystem::path scratch_file(const std::string& name, std::string_view bytes) {
  struct Folder {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("graspscope-fuzz-" + std::to_string(::getpid()));
    Folder() { std::filesystem::create_directories(path); }
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder;
  const std::filesystem::path path = folder.path / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

// The first byte picks one of the names (a file's extension), the rest is the content.
template <std::size_t N>
std::filesystem::path scratch_file_named(const char* const (&names)[N], const std::uint8_t* data,
                                         std::size_t size) {
  if (size == 0) return scratch_file(names[0], {});
  return scratch_file(names[data[0] % N], as_text(data + 1, size - 1));
}

template <typename Read>
void refuse_only_with_error(Read read) {
  try {
    read();
  } catch (const graspscope::Error&) {
  }
}

}  // namespace graspscope::fuzz
