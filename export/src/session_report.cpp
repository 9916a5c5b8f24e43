#include "session_report.hpp"

#include "graspscope/export/saved_session.hpp"
#include "graspscope/export/viewer_data.hpp"
#include "graspscope/export/viewer_page.hpp"
#include "html_page.hpp"

namespace graspscope::exporting {

std::string session_report_html(const std::filesystem::path& results_json,
                                const std::string& session_yaml,
                                const std::vector<ReportFigure>& figures) {
  const SavedSession saved = read_saved_session(results_json);
  SessionViewFiles files;
  files.depth = data_uri(depth_view_png(saved.depth), "image/png");
  if (!saved.color.empty()) files.color = figure_data_uri(saved.folder / "color.png");
  for (const ReportFigure& f : figures) {
    const auto [width_in, height_in] = png_page_inches(f.file);
    files.figures.push_back(
        {f.file.filename().string(), f.caption, figure_data_uri(f.file), width_in, height_in});
  }
  files.session_yaml = session_yaml;
  nlohmann::json view = session_view_json(saved, files);
  view["id"] = kReportRunId;
  // Not the folder's name: the same session gives the same report wherever it is written.
  view["name"] = "report";
  view["title"] = "report";
  const nlohmann::json answers = {{std::string("runs/") + kReportRunId + "/session", view}};
  return report_viewer_page("graspscope session", answers, std::string("session/") + kReportRunId);
}

}  // namespace graspscope::exporting
