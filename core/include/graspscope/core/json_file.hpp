// JSON files: reading with errors that name the file, line and column; atomic, deterministic
// writing (sorted keys come from nlohmann's std::map-backed objects).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "graspscope/core/export.hpp"

namespace graspscope {

GRASPSCOPE_CORE_API nlohmann::json read_json_file(const std::filesystem::path& path);
GRASPSCOPE_CORE_API void write_json_file(const std::filesystem::path& path,
                                         const nlohmann::json& value);

}  // namespace graspscope
