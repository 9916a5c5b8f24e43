// What the HTML reports share: escaping text, and figures embedded as data URIs so that a report
// is one self-contained file.
#pragma once

#include <filesystem>
#include <string>

namespace graspscope::exporting {

std::string html_escape(const std::string& text);
// "data:image/png;base64,..." (or svg+xml) of a figure file.
std::string figure_data_uri(const std::filesystem::path& figure);

}  // namespace graspscope::exporting
