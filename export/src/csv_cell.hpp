// A CSV cell as spreadsheets and Python's csv module read it back: quoted, with its quotes
// doubled, when it holds a comma, a quote or a line break.
#pragma once

#include <string>

namespace graspscope::exporting {

std::string csv_cell(const std::string& text);

}  // namespace graspscope::exporting
