#include "session_report.hpp"

#include <cstdio>
#include <sstream>

#include "html_page.hpp"

namespace graspscope::exporting {
namespace {

std::string fixed(double v, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

std::string iteration_name(int index) {
  return index == 0 ? std::string("seeds") : "iteration " + std::to_string(index);
}

}  // namespace

std::string session_report_html(const nlohmann::json& results, const std::string& session_yaml,
                                const std::vector<ReportFigure>& figures,
                                const nlohmann::json& timings) {
  std::ostringstream h;
  const nlohmann::json& best = results["best"];
  const nlohmann::json& grasp = best["grasp"];
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>graspscope session</title>\n"
    << "<style>body{font-family:DejaVu Sans,sans-serif;max-width:1100px;margin:2em auto;}"
       "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 8px;text-align:"
       "right}td.l,th.l{text-align:left}img{max-width:100%}figure{margin:1.5em 0}"
       "pre{background:#f6f6f6;padding:1em;overflow:auto}</style></head><body>\n";
  const std::size_t objects = results["objects"].size();
  h << "<h1>Session</h1>\n<p>" << objects << (objects == 1 ? " object" : " objects")
    << ", scorer <b>" << html_escape(results["scorer"]["kind"].get<std::string>()) << "</b> ("
    << results["scorer"]["classes"] << " classes), seed " << results["seed"] << ".</p>\n";
  h << "<h2>Best grasp</h2>\n<p>E = <b>" << fixed(best["expected"].get<double>(), 3)
    << "</b>, class " << best["class"] << ", from " << iteration_name(best["iteration"].get<int>())
    << " (candidate #" << best["id"] << "): centre (" << fixed(grasp["center"][0].get<double>(), 1)
    << ", " << fixed(grasp["center"][1].get<double>(), 1) << ") px, angle "
    << fixed(grasp["angle"].get<double>() * 180 / 3.14159265358979323846, 1) << " deg, depth "
    << fixed(grasp["depth"].get<double>(), 4) << " m.</p>\n";

  h << "<h2>Cross-entropy method</h2>\n<table><tr><th class=\"l\">iteration</th><th>candidates"
       "</th><th>elites</th><th>outliers dropped</th><th>best E</th><th>mean E</th><th>mixture "
       "components</th><th>draws off the mask</th></tr>\n";
  for (const auto& it : results["iterations"]) {
    std::size_t elites = 0, outliers = 0;
    double top = 0.0, sum = 0.0;
    for (const auto& c : it["candidates"]) {
      elites += c["elite"].get<bool>();
      outliers += c["outlier"].get<bool>();
      top = std::max(top, c["expected"].get<double>());
      sum += c["expected"].get<double>();
    }
    const std::size_t n = it["candidates"].size();
    h << "<tr><td class=\"l\">" << iteration_name(it["index"].get<int>()) << "</td><td>" << n
      << "</td><td>" << elites << "</td><td>" << outliers << "</td><td>" << fixed(top, 3)
      << "</td><td>" << fixed(n > 0 ? sum / n : 0.0, 3) << "</td><td>"
      << (it["gmm"].is_null() ? std::string("-") : std::to_string(it["gmm"]["weights"].size()))
      << "</td><td>" << it["rejected_draws"] << "</td></tr>\n";
  }
  h << "</table>\n";

  for (const auto& f : figures) {
    h << "<figure><img alt=\"" << html_escape(f.caption) << "\" src=\"" << figure_data_uri(f.file)
      << "\"><figcaption>" << html_escape(f.caption) << " ("
      << html_escape(f.file.filename().string()) << ")</figcaption></figure>\n";
  }

  h << "<h2>Diagnostics</h2>\n";
  if (!results["sampler"].is_null() && results["sampler"].contains("summary"))
    h << "<p>Sampler: " << html_escape(results["sampler"]["summary"].get<std::string>())
      << "</p>\n";
  if (const auto& f = results["grasp_function"]; !f.is_null()) {
    h << "<p>Grasp function: " << f["rows"] << " x " << f["cols"] << " cells of " << f["step"]
      << " px, " << f["grasps_scored"] << " grasps scored; kernel sigma "
      << fixed(f["sigma_px"].get<double>(), 2) << " px at "
      << fixed(f["grasp_depth"].get<double>(), 3) << " m; raw peak E "
      << fixed(f["raw_peak"]["expected"].get<double>(), 3) << ", smoothed peak E "
      << fixed(f["smoothed_peak"]["expected"].get<double>(), 3) << ".</p>\n";
  }
  h << "<p>Warnings: " << (results["warnings"].empty() ? "none." : "") << "</p>\n<ul>";
  for (const auto& w : results["warnings"])
    h << "<li>" << html_escape(w.get<std::string>()) << "</li>";
  h << "</ul>\n<h2>Timings</h2>\n<table><tr><th class=\"l\">stage</th><th>seconds</th></tr>\n";
  for (const auto& t : timings["stages"])
    h << "<tr><td class=\"l\">" << html_escape(t["stage"].get<std::string>()) << "</td><td>"
      << fixed(t["seconds"].get<double>(), 3) << "</td></tr>\n";
  h << "</table>\n<h2>The session as run</h2>\n<pre>" << html_escape(session_yaml) << "</pre>\n"
    << "<p>Numbers: <a href=\"results.json\">results.json</a>.</p>\n</body></html>\n";
  return h.str();
}

}  // namespace graspscope::exporting
