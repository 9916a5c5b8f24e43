#include "graspscope/core/json_file.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope {

nlohmann::json read_json_file(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  // The key path being read, for a number beyond double range ("a.b"): nlohmann reports that
  // without a position.
  std::vector<std::string> keys;
  const auto track = [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    if (event == nlohmann::json::parse_event_t::key && depth > 0) {
      keys.resize(static_cast<std::size_t>(depth));
      keys.back() = parsed.get<std::string>();
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, track);
  } catch (const nlohmann::json::out_of_range& e) {
    std::string what = e.what();
    const auto number = what.find("parsing '");
    what = number == std::string::npos ? "a number" : "the number " + what.substr(number + 8);
    std::string key;
    for (const auto& k : keys)
      if (!k.empty()) key += (key.empty() ? "" : ".") + k;
    throw_file_error(path, what + (key.empty() ? "" : " at key '" + key + "'") +
                               " is beyond the range of a double");
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t at = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const auto line = 1 + std::count(text.begin(), text.begin() + at, '\n');
    const auto last_newline = text.rfind('\n', at == 0 ? 0 : at - 1);
    const auto column = last_newline == std::string::npos ? at + 1 : at - last_newline;
    throw_file_error(path, "invalid JSON at line " + std::to_string(line) + ", column " +
                               std::to_string(column));
  }
}

bool has_schema(const nlohmann::json& j, std::string_view schema) {
  if (!j.is_object()) return false;
  const auto it = j.find("schema");
  return it != j.end() && it->is_string() && it->get_ref<const std::string&>() == schema;
}

void write_json_file(const std::filesystem::path& path, const nlohmann::json& value) {
  write_file_atomically(path, value.dump(2) + "\n");
}

}  // namespace graspscope
