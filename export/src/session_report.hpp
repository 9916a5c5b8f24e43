// report.html of a session: one self-contained page with its figures embedded, the best grasp,
// the CEM's progress per iteration, the sampler's and the grasp function's diagnostics, the
// warnings, the timings and the session as run.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace graspscope::exporting {

struct ReportFigure {
  std::filesystem::path file;  // a PNG or SVG in the folder
  std::string caption;
};

// results: results.json's content; session_yaml: the session as run; timings: timings.json's.
std::string session_report_html(const nlohmann::json& results, const std::string& session_yaml,
                                const std::vector<ReportFigure>& figures,
                                const nlohmann::json& timings);

}  // namespace graspscope::exporting
