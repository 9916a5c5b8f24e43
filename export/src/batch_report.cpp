#include "graspscope/export/batch_report.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "batch_page.hpp"
#include "csv_cell.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/parallel.hpp"
#include "graspscope/export/saved_session.hpp"
#include "graspscope/overlays/grasp_grid_figure.hpp"
#include "graspscope/overlays/png_file.hpp"
#include "graspscope/overlays/strip_figure.hpp"
#include "html_page.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;
namespace {

constexpr int kThumbnailWidth = 240;  // px: drawn 120 px wide, sharp on a high-density screen

template <typename T>
nlohmann::json optional_json(const std::optional<T>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json();
}

nlohmann::json row_json(const BatchRow& r) {
  return nlohmann::json{
      {"id", r.id},
      {"kind", r.kind},
      {"object", r.object},
      {"pose", optional_json(r.pose)},
      {"scorer", r.scorer},
      {"seed", optional_json(r.seed)},
      {"state", r.state},
      {"folder", r.folder.string()},
      {"best_expected", optional_json(r.best_expected)},
      {"best_class", optional_json(r.best_class)},
      {"elite_expected", r.elite_expected},
      {"grasps_sampled", optional_json(r.grasps_sampled)},
      {"accuracy", optional_json(r.accuracy)},
      {"mae", optional_json(r.mae)},
      {"off_by_one", optional_json(r.off_by_one)},
      {"qwk", optional_json(r.qwk)},
      {"samples", optional_json(r.samples)},
      {"datapoints", optional_json(r.datapoints)},
      {"damaged_shards", optional_json(r.damaged_shards)},
      {"positives", optional_json(r.positives)},
      {"warnings", r.warnings},
      {"failure", r.failure.empty() ? nlohmann::json() : nlohmann::json(r.failure)},
      {"exit_code", optional_json(r.exit_code)},
      {"seconds", optional_json(r.seconds)}};
}

std::string number_text(const std::optional<double>& value) {
  if (!value) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", *value);
  return text;
}

template <typename T>
std::string integer_text(const std::optional<T>& value) {
  return value ? std::to_string(*value) : std::string();
}

std::string summary_csv(const BatchReport& report) {
  std::ostringstream out;
  out << "id,kind,object,pose,scorer,seed,state,best_expected,best_class,elite_expected,"
         "grasps_sampled,warnings,accuracy,mae,off_by_one,qwk,samples,datapoints,damaged_shards,"
         "positives,exit_code,failure,seconds\n";
  for (const BatchRow& r : report.rows) {
    std::string elites;
    for (const double e : r.elite_expected)
      elites.append(elites.empty() ? "" : ";").append(number_text(e));
    out << r.id << ',' << r.kind << ',' << csv_cell(r.object) << ',' << integer_text(r.pose) << ','
        << csv_cell(r.scorer) << ',' << integer_text(r.seed) << ',' << r.state << ','
        << number_text(r.best_expected) << ',' << integer_text(r.best_class) << ',' << elites << ','
        << integer_text(r.grasps_sampled) << ',' << r.warnings.size() << ','
        << number_text(r.accuracy) << ',' << number_text(r.mae) << ',' << number_text(r.off_by_one)
        << ',' << number_text(r.qwk) << ',' << integer_text(r.samples) << ','
        << integer_text(r.datapoints) << ',' << integer_text(r.damaged_shards) << ','
        << integer_text(r.positives) << ',' << integer_text(r.exit_code) << ','
        << csv_cell(r.failure) << ',' << number_text(r.seconds) << '\n';
  }
  return out.str();
}

std::string counts_text(const BatchReport& report) {
  std::size_t done = 0, failed = 0, missing = 0;
  for (const BatchRow& r : report.rows) {
    done += r.state == "done";
    failed += r.state == "failed";
    missing += r.state == "missing";
  }
  return std::to_string(report.rows.size()) + " items: " + std::to_string(done) + " done, " +
         std::to_string(failed) + " failed, " + std::to_string(missing) + " not run";
}

std::string index_html(const BatchReport& report, const fs::path& dir,
                       const nlohmann::json& figures) {
  // The images on all cores, each row's into its own slot.
  std::vector<std::string> thumbnails(report.rows.size()), figures_of(report.rows.size());
  parallel_for(report.rows.size(), [&](std::size_t i) {
    const BatchRow& r = report.rows[i];
    if (!r.thumbnail.empty())
      thumbnails[i] =
          data_uri(overlays::png_thumbnail(dir / r.thumbnail, kThumbnailWidth), "image/png");
    if (!r.figure.empty()) figures_of[i] = figure_data_uri(dir / r.figure);
  });
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < report.rows.size(); ++i) {
    const BatchRow& r = report.rows[i];
    nlohmann::json j = row_json(r);
    j["description"] = r.description;
    j["log"] = (fs::path("logs") / (r.id + ".log")).string();
    if (r.state == "done") j["report"] = (r.folder / "report.html").string();
    if (!thumbnails[i].empty()) j["thumbnail"] = std::move(thumbnails[i]);
    if (!figures_of[i].empty()) j["figure"] = std::move(figures_of[i]);
    rows.push_back(std::move(j));
  }
  const nlohmann::json data{{"title", report.title},
                            {"counts", counts_text(report)},
                            {"rows", rows},
                            {"figures", figures}};
  const std::string_view script = batch_page_file("batch.js");
  GS_CHECK(script.find("</script") == std::string_view::npos, "batch.js can be inlined");
  const std::string json = script_safe_json(data);
  const std::string title = html_escape(report.title);
  return filled(batch_page_file("batch.html"), {{"{{title}}", title},
                                                {"{{style}}", batch_page_file("batch.css")},
                                                {"{{data}}", json},
                                                {"{{script}}", script}});
}

// Names in the order they first appear.
void add_once(std::vector<std::string>& names, const std::string& name) {
  if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
}

std::string object_and_pose(const BatchRow& r, bool poses_differ) {
  return poses_differ && r.pose ? r.object + " (pose " + std::to_string(*r.pose) + ")" : r.object;
}

struct Figure {
  std::string file, caption;
};

// The figures across session items; none when no session item is done.
std::vector<Figure> write_figures(const BatchReport& report, const fs::path& dir,
                                  Manifest& manifest) {
  std::vector<const BatchRow*> sessions;
  std::map<std::string, std::set<int>> poses;
  for (const BatchRow& r : report.rows) {
    if (r.kind != "session") continue;
    sessions.push_back(&r);
    poses[r.object].insert(r.pose.value_or(0));
  }
  const bool any_done = std::any_of(sessions.begin(), sessions.end(),
                                    [](const BatchRow* r) { return r->state == "done"; });
  if (!any_done) return {};
  std::vector<Figure> figures;
  const auto publish = [&](const std::string& file, const std::string& kind,
                           const std::string& caption) {
    manifest.add(file, kind);
    figures.push_back({file, caption});
  };

  overlays::StripFigure strip;
  for (const BatchRow* r : sessions) {
    auto group = std::find_if(strip.groups.begin(), strip.groups.end(),
                              [&](const overlays::StripGroup& g) { return g.name == r->scorer; });
    if (group == strip.groups.end()) {
      strip.groups.push_back({r->scorer, {}});
      group = strip.groups.end() - 1;
    }
    if (r->best_expected) group->values.push_back(*r->best_expected);
  }
  strip.title = "best E of each item, by scorer";
  overlays::write_strip_figure(strip, dir / "best_expected.png");
  publish("best_expected.png", "the best expected quality of every item, by scorer",
          "Best expected quality E of each finished item (one point an object, pose and seed), "
          "by scorer; boxes: median, quartiles, whiskers at 1.5 IQR.");

  // One cell per object (and pose) and scorer: its first seed's item.
  overlays::GraspGridFigure grid;
  std::map<std::pair<std::string, std::string>, const BatchRow*> first;
  for (const BatchRow* r : sessions) {
    const std::string row = object_and_pose(*r, poses[r->object].size() > 1);
    add_once(grid.rows, row);
    add_once(grid.columns, r->scorer);
    first.emplace(std::pair{row, r->scorer}, r);
  }
  bool gripper_set = false;
  for (const std::string& row : grid.rows) {
    for (const std::string& column : grid.columns) {
      overlays::GraspGridCell cell;
      const auto found = first.find({row, column});
      if (found == first.end()) {
        cell.note = "not in the batch";
      } else if (found->second->state != "done") {
        cell.note = found->second->state == "failed" ? "failed" : "missing";
      } else {
        const SavedSession saved = read_saved_session(dir / found->second->folder / "results.json");
        const sessions::CemCandidate& best = saved.cem.best();
        cell.depth = saved.depth;
        cell.intrinsics = saved.intrinsics;
        cell.grasp = best.grasp;
        cell.expected = best.quality.expected;
        cell.quality_class = best.quality.most_likely;
        if (!gripper_set) grid.gripper = saved.gripper, gripper_set = true;
      }
      grid.cells.push_back(std::move(cell));
    }
  }
  grid.title = "best grasp per object and scorer (first seed)";
  overlays::write_grasp_grid_figure(grid, dir / "final_grasps.png");
  publish("final_grasps.png", "the best grasp of each object and scorer, first seed",
          "The best grasp found for each object (rows) by each scorer (columns), from the first "
          "seed, on the depth image; colour and caption: its E and class.");
  return figures;
}

}  // namespace

void write_batch_report(const BatchReport& report, const fs::path& dir, Manifest& manifest) {
  nlohmann::json rows = nlohmann::json::array();
  for (const BatchRow& r : report.rows) rows.push_back(row_json(r));
  write_file_atomically(
      dir / "summary.json",
      nlohmann::json{{"schema", kBatchSchema}, {"title", report.title}, {"items", rows}}.dump(2) +
          "\n");
  manifest.add("summary.json", std::string(kBatchSchema) + ": one entry per item");
  write_file_atomically(dir / "summary.csv", summary_csv(report));
  manifest.add("summary.csv", "one row per item (the columns of summary.json)");
  nlohmann::json figures = nlohmann::json::array();
  for (const Figure& f : write_figures(report, dir, manifest))
    figures.push_back({{"src", figure_data_uri(dir / f.file)}, {"caption", f.caption}});
  write_file_atomically(dir / "index.html", index_html(report, dir, figures));
  manifest.add("index.html", "the batch report: items, figures across items, models, failures");
}

}  // namespace graspscope::exporting
