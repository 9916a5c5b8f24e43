// What the HTML reports share: escaping text, and figures embedded as data URIs so that a report
// is one self-contained file.
#pragma once

#include <filesystem>
#include <string>

namespace graspscope::exporting {

std::string html_escape(const std::string& text);
// "data:MIME;base64,..." of bytes.
std::string data_uri(const std::string& bytes, const std::string& mime);
// The data URI of a figure file: image/png, or image/svg+xml for .svg.
std::string figure_data_uri(const std::filesystem::path& figure);

}  // namespace graspscope::exporting
