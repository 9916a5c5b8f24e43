// The "did you mean" of a misspelt key or name, for every reader that rejects unknown words.
#pragma once

#include <string>
#include <vector>

#include "graspscope/core/export.hpp"

namespace graspscope {

// " (did you mean 'x'?)" for the nearest of known by edit distance, when one is within a third
// of the word; else "".
GRASPSCOPE_CORE_API std::string did_you_mean(const std::string& word,
                                             const std::vector<std::string>& known);

}  // namespace graspscope
