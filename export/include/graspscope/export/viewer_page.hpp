// The viewer's page: one HTML file holding the viewer's style and script. `graspscope serve`
// serves it (the page asks the server's API for what it shows); every report.html is the same
// page with its answers embedded, read-only, working from file:// with no server and no network.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "graspscope/export/export.hpp"

namespace graspscope::exporting {

// The id the page of a report knows its one run by.
constexpr char kReportRunId[] = "0000000000000000";

// The page as the server sends it.
GRASPSCOPE_EXPORT_API std::string served_viewer_page();

// A self-contained report: `answers` maps each API path the page asks for ("runs",
// "runs/ID/session", ...) to the server's answer, and `start` is the view it opens first
// ("session/ID"). The same arguments give the same bytes.
GRASPSCOPE_EXPORT_API std::string report_viewer_page(const std::string& title,
                                                     const nlohmann::json& answers,
                                                     const std::string& start);

// One of the page's own files by name (viewer.html, viewer.css, viewer.js); empty if none.
GRASPSCOPE_EXPORT_API std::string_view viewer_file(std::string_view name);

}  // namespace graspscope::exporting
