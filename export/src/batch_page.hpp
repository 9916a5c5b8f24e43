// The batch report page's own files (batch.html, batch.css, batch.js), compiled into the library.
#pragma once

#include <string_view>

namespace graspscope::exporting {

// The file's bytes by name; empty for an unknown name.
std::string_view batch_page_file(std::string_view name);

}  // namespace graspscope::exporting
