#include "graspscope/core/stable_id.hpp"

#include <cstdint>
#include <cstdio>

namespace graspscope {

std::string stable_id(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

}  // namespace graspscope
