#include "graspscope/core/json_file.hpp"

#include <algorithm>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope {

nlohmann::json read_json_file(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t at = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const auto line = 1 + std::count(text.begin(), text.begin() + at, '\n');
    const auto last_newline = text.rfind('\n', at == 0 ? 0 : at - 1);
    const auto column = last_newline == std::string::npos ? at + 1 : at - last_newline;
    throw_file_error(path, "invalid JSON at line " + std::to_string(line) + ", column " +
                               std::to_string(column));
  }
}

void write_json_file(const std::filesystem::path& path, const nlohmann::json& value) {
  write_file_atomically(path, value.dump(2) + "\n");
}

}  // namespace graspscope
