// The toolkit's version, as recorded in every manifest.json.
#pragma once

#include "graspscope/core/export.hpp"

namespace graspscope {

GRASPSCOPE_CORE_API const char* version();

}  // namespace graspscope
