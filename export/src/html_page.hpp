// What the HTML reports share: escaping text, and figures embedded as data URIs so that a report
// is one self-contained file.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace graspscope::exporting {

std::string html_escape(const std::string& text);
// "data:MIME;base64,..." of bytes.
std::string data_uri(const std::string& bytes, const std::string& mime);
// The data URI of a figure file: image/png, or image/svg+xml for .svg.
std::string figure_data_uri(const std::filesystem::path& figure);
// A PNG figure's page in inches, {width, height}, from its size and the DPI of its pHYs chunk
// (as Canvas writes it); {0, 0} for another file or a PNG that does not give its DPI.
std::pair<double, double> png_page_inches(const std::filesystem::path& figure);

// A page template with its markers ("{{title}}", ...) replaced: the template holds each once, in
// the order given, and nothing inserted is ever taken for a marker.
std::string filled(std::string_view page,
                   const std::vector<std::pair<std::string_view, std::string_view>>& parts);
// JSON for a <script type="application/json"> element, safe to inline (no '<' in it).
std::string script_safe_json(const nlohmann::json& j);

}  // namespace graspscope::exporting
