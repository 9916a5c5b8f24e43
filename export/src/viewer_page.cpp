#include "graspscope/export/viewer_page.hpp"

#include <utility>
#include <vector>

#include "graspscope/core/error.hpp"
#include "html_page.hpp"

namespace graspscope::exporting {
namespace {

// Fills the template's markers, which it holds once each in this order, scanning on from each
// inserted text so that nothing inserted is ever taken for a marker.
std::string filled(std::string_view page,
                   const std::vector<std::pair<std::string_view, std::string_view>>& parts) {
  std::string out;
  std::size_t from = 0;
  for (const auto& [marker, with] : parts) {
    const std::size_t at = page.find(marker, from);
    GS_CHECK(at != std::string_view::npos, "viewer.html has its markers in order");
    out.append(page.substr(from, at - from)).append(with);
    from = at + marker.size();
  }
  return out.append(page.substr(from));
}

// JSON inside <script type="application/json">: every '<' (which JSON holds only inside strings)
// is written \u003c, so that no "</script>" or "<!--" in the data can end the element or change
// how the page is parsed; JSON reads it back as the same text.
std::string script_safe_json(const nlohmann::json& j) {
  const std::string text = j.dump();
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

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
