#include "graspscope/export/viewer_page.hpp"

#include "graspscope/core/error.hpp"
#include "html_page.hpp"

namespace graspscope::exporting {
namespace {

std::string viewer_page(const std::string& title, const std::string& data) {
  const std::string_view script = viewer_file("viewer.js");
  GS_CHECK(script.find("</script") == std::string_view::npos, "viewer.js can be inlined");
  return filled(viewer_file("viewer.html"), {{"{{title}}", html_escape(title)},
                                             {"{{style}}", viewer_file("viewer.css")},
                                             {"{{data}}", data},
                                             {"{{script}}", script}});
}

}  // namespace

std::string served_viewer_page() { return viewer_page("graspscope", "null"); }

std::string report_viewer_page(const std::string& title, const nlohmann::json& answers,
                               const std::string& start) {
  return viewer_page(title, script_safe_json({{"answers", answers}, {"start", start}}));
}

}  // namespace graspscope::exporting
