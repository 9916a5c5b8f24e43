// The viewer's page as a report: its data survives embedding whatever text it holds, nothing in
// it can close the page's script, and the same answers give the same bytes.
#include "graspscope/export/viewer_page.hpp"

#include <gtest/gtest.h>

namespace graspscope::exporting {
namespace {

// The JSON inside <script type="application/json" id="graspscope-data">.
nlohmann::json embedded_data(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"graspscope-data\">";
  const std::size_t from = page.find(open) + open.size();
  const std::size_t to = page.find("</script>", from);
  return nlohmann::json::parse(page.substr(from, to - from));
}

TEST(ViewerPage, EmbeddedAnswersCannotBreakOutOfTheirScript) {
  const std::string hostile = "</script><script>alert(1)</script> {{script}} {{data}}";
  const nlohmann::json answers = {{"runs/0000000000000000/session", {{"title", hostile}}}};
  const std::string page = report_viewer_page(hostile, answers, "session/0000000000000000");
  EXPECT_EQ(page.find("<script>alert(1)"), std::string::npos);
  const nlohmann::json data = embedded_data(page);
  EXPECT_EQ(data.at("answers"), answers);
  EXPECT_EQ(data.at("start"), "session/0000000000000000");
  // The title is HTML-escaped, and the page's own script is there once.
  EXPECT_NE(page.find("<title>&lt;/script&gt;"), std::string::npos);
  const std::string_view script = viewer_file("viewer.js");
  ASSERT_FALSE(script.empty());
  EXPECT_NE(page.find(script), std::string::npos);
  EXPECT_EQ(report_viewer_page(hostile, answers, "session/0000000000000000"), page);
}

TEST(ViewerPage, TheServedPageAsksTheApi) {
  const std::string page = served_viewer_page();
  EXPECT_TRUE(embedded_data(page).is_null());
  EXPECT_NE(page.find("fetch(\"api/\""), std::string::npos);
  EXPECT_TRUE(viewer_file("no_such_file.js").empty());
}

}  // namespace
}  // namespace graspscope::exporting
