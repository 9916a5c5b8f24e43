// JSON files: reading with errors that name the file, line and column; atomic, deterministic
// writing (sorted keys come from nlohmann's std::map-backed objects).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string_view>

#include "graspscope/core/export.hpp"

namespace graspscope {

GRASPSCOPE_CORE_API nlohmann::json read_json_file(const std::filesystem::path& path);
// Whether j is an object whose "schema" is the string schema (a file of the kind a reader takes).
GRASPSCOPE_CORE_API bool has_schema(const nlohmann::json& j, std::string_view schema);

GRASPSCOPE_CORE_API void write_json_file(const std::filesystem::path& path,
                                         const nlohmann::json& value);

}  // namespace graspscope
