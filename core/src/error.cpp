#include "graspscope/core/error.hpp"

#include <string>

namespace graspscope {

std::string printable_line(std::string_view text) {
  constexpr std::string_view kBlank = " \t\r";
  std::string joined;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
    const std::size_t first = line.find_first_not_of(kBlank);
    if (first == std::string_view::npos) continue;
    line = line.substr(first, line.find_last_not_of(kBlank) - first + 1);
    if (!joined.empty()) joined += "; ";
    for (const char c : line) {
      const auto byte = static_cast<unsigned char>(c);
      if (c == '\t') {
        joined += ' ';
      } else if (byte < 0x20 || byte == 0x7f) {
        constexpr char kHex[] = "0123456789abcdef";
        joined += "\\x";
        joined += kHex[byte >> 4];
        joined += kHex[byte & 0xf];
      } else {
        joined += c;
      }
    }
  }
  return joined;
}

Error::Error(std::string_view what) : std::runtime_error(printable_line(what)) {}

Error::~Error() = default;

void throw_file_error(const std::filesystem::path& path, std::string_view what) {
  throw Error(path.string() + ": " + std::string(what));
}

RunError::RunError(std::string_view what) : std::runtime_error(printable_line(what)) {}

RunError::~RunError() = default;

void throw_file_run_error(const std::filesystem::path& path, std::string_view what) {
  throw RunError(path.string() + ": " + std::string(what));
}

void fail_invariant(const char* file, int line, const char* condition, std::string_view detail) {
  throw InvariantError(std::string(file) + ":" + std::to_string(line) +
                       ": internal check failed (" + condition + "): " + std::string(detail));
}

}  // namespace graspscope
