// report.html of a session: the viewer's page with the session's answers embedded (the depth and
// colour images and every figure as data URIs), read-only and working from file:// with no
// server: the iteration slider, the layers, hover and zoom, the CEM's progress per iteration,
// the diagnostics, the warnings and the session as run. The same session gives the same bytes.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace graspscope::exporting {

struct ReportFigure {
  std::filesystem::path file;  // a PNG or SVG in the folder
  std::string caption;
};

// results_json: the session's results.json, written with every file it names.
std::string session_report_html(const std::filesystem::path& results_json,
                                const std::string& session_yaml,
                                const std::vector<ReportFigure>& figures);

}  // namespace graspscope::exporting
