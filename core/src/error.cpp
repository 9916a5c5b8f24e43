#include "graspscope/core/error.hpp"

#include <string>

namespace graspscope {

void throw_file_error(const std::filesystem::path& path, std::string_view what) {
  throw Error(path.string() + ": " + std::string(what));
}

void fail_invariant(const char* file, int line, const char* condition, std::string_view detail) {
  throw InvariantError(std::string(file) + ":" + std::to_string(line) +
                       ": internal check failed (" + condition + "): " + std::string(detail));
}

}  // namespace graspscope
