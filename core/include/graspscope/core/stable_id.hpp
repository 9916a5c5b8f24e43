// A short name that stays the same for the same text on every machine and run: the ids of
// served runs and of batch items, and the identity of a dataset.
#pragma once

#include <string>
#include <string_view>

#include "graspscope/core/export.hpp"

namespace graspscope {

// The 64-bit FNV-1a hash of text as 16 lower-case hex digits.
GRASPSCOPE_CORE_API std::string stable_id(std::string_view text);

}  // namespace graspscope
