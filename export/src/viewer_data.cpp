#include "graspscope/export/viewer_data.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "graspscope/core/error.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "graspscope/overlays/png_file.hpp"

namespace graspscope::exporting {
namespace {

std::string hex_color(const overlays::Rgb& c) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", c.r, c.g, c.b);
  return text;
}

// A grid as rows of numbers, null where it is NaN (JSON has no NaN).
nlohmann::json grid_json(const cv::Mat& grid) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < grid.rows; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < grid.cols; ++c) {
      const double v = grid.at<double>(r, c);
      row.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

// saved: the run's iterations in results.json, for what CemResult does not keep (the mixtures).
nlohmann::json run_json(const std::string& name, const sessions::CemResult& cem,
                        const nlohmann::json& saved, const render::CameraIntrinsics& camera) {
  nlohmann::json iterations = nlohmann::json::array();
  for (std::size_t i = 0; i < cem.iterations.size(); ++i) {
    const sessions::CemIteration& it = cem.iterations[i];
    const nlohmann::json& gmm = saved.at(i).at("gmm");
    nlohmann::json candidates = nlohmann::json::array();
    for (const sessions::CemCandidate& c : it.candidates)
      candidates.push_back({{"id", c.id},
                            {"x", c.grasp.center.x()},
                            {"y", c.grasp.center.y()},
                            {"angle", c.grasp.angle},
                            {"width_px", c.grasp.width_px(camera)},
                            {"depth", c.grasp.depth},
                            {"E", c.quality.expected},
                            {"class", c.quality.most_likely},
                            {"p", c.quality.p},
                            {"elite", c.elite},
                            {"outlier", c.outlier}});
    iterations.push_back({{"index", it.index},
                          {"candidates", std::move(candidates)},
                          {"components", gmm.is_null() ? 0 : gmm.at("weights").size()},
                          {"rejected_draws", it.rejected_draws}});
  }
  return {{"name", name},
          {"iterations", std::move(iterations)},
          {"best", {{"iteration", cem.best_iteration}, {"id", cem.best().id}}}};
}

}  // namespace

std::string depth_view_png(const cv::Mat& depth) {
  GS_CHECK(depth.type() == CV_32FC1, "depth is float32");
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x)
      if (const float d = depth.at<float>(y, x); std::isfinite(d) && d > 0) {
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
  // gray_r over the middle of its range: near light, far mid-grey, so that grasps in any colour
  // of the quality maps stand out on the table as well as on the objects.
  const overlays::Colormap map = overlays::Colormap::named("gray_r");
  constexpr double kNear = 0.08, kFar = 0.68;  // the map's ends used for the nearest and farthest
  cv::Mat bgr(depth.rows, depth.cols, CV_8UC3);
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const float d = depth.at<float>(y, x);
      const overlays::Rgb c =
          std::isfinite(d) && d > 0
              ? map.at(kNear + (kFar - kNear) * (hi > lo ? (d - lo) / (hi - lo) : 0.5))
              : overlays::kNoReturnColor;
      bgr.at<cv::Vec3b>(y, x) = {c.b, c.g, c.r};
    }
  return overlays::png_bytes(bgr);
}

nlohmann::json colormap_view_json(const std::string& name) {
  const overlays::Colormap map = overlays::Colormap::named(name);
  nlohmann::json table = nlohmann::json::array();
  for (int i = 0; i < 256; ++i) table.push_back(hex_color(map.at((i + 0.5) / 256.0)));
  return table;
}

nlohmann::json session_view_json(const SavedSession& s, const SessionViewFiles& files) {
  const nlohmann::json& r = s.results;
  const render::CameraIntrinsics& k = s.intrinsics;
  nlohmann::json runs =
      nlohmann::json::array({run_json(s.scorer_name, s.cem, r.at("iterations"), k)});
  if (s.comparison)
    runs.push_back(run_json(s.comparison->first, s.comparison->second,
                            r.at("comparison").at("iterations"), k));
  nlohmann::json figures = figures_json(files.figures);
  nlohmann::json function = nullptr;
  if (s.grasp_function) {
    const sessions::GraspFunction& f = *s.grasp_function;
    function = {{"step", f.step},
                {"origin", {f.origin.x(), f.origin.y()}},
                {"rows", f.raw.rows},
                {"cols", f.raw.cols},
                {"raw", grid_json(f.raw)},
                {"smoothed", grid_json(f.smoothed)},
                {"raw_peak", {f.raw_peak.x(), f.raw_peak.y()}},
                {"smoothed_peak", {f.smoothed_peak.x(), f.smoothed_peak.y()}},
                {"raw_peak_E", f.raw_peak_value},
                {"smoothed_peak_E", f.smoothed_peak_value},
                {"grasps_scored", f.grasps_scored},
                {"sigma_px", f.sigma_px},
                {"grasp_depth", f.grasp_depth}};
  }
  std::string cmap = "viridis";
  if (const auto outputs = r.at("session").find("outputs"); outputs != r.at("session").end())
    cmap = outputs->value("quality_cmap", cmap);
  return {{"kind", "session"},
          {"title", s.folder.filename().string()},
          {"seed", r.value("seed", nlohmann::json(nullptr))},
          {"warnings", r.value("warnings", nlohmann::json::array())},
          {"width", k.width},
          {"height", k.height},
          {"camera",
           {{"fx", k.fx},
            {"fy", k.fy},
            {"cx", k.cx},
            {"cy", k.cy},
            {"pose_camera_to_world", r.at("camera").at("pose_camera_to_world")}}},
          {"gripper", r.at("gripper")},
          {"class_values", r.at("scorer").at("class_values")},
          {"colormap", {{"name", cmap}, {"table", colormap_view_json(cmap)}}},
          {"images", {{"depth", files.depth}, {"color", files.color}}},
          {"runs", std::move(runs)},
          {"grasp_function", std::move(function)},
          {"sampler_summary", r.at("sampler").value("summary", "")},
          {"objects", r.value("objects", nlohmann::json::array())},
          {"figures", std::move(figures)},
          {"session_yaml", files.session_yaml}};
}

nlohmann::json figures_json(const std::vector<ViewFigure>& figures) {
  nlohmann::json out = nlohmann::json::array();
  for (const ViewFigure& f : figures) {
    nlohmann::json figure = {{"file", f.file}, {"caption", f.caption}, {"src", f.src}};
    if (f.width_in > 0 && f.height_in > 0) {
      figure["width_in"] = f.width_in;
      figure["height_in"] = f.height_in;
    }
    out.push_back(std::move(figure));
  }
  return out;
}

nlohmann::json confusion_cell_json(const ConfusionSamples& s, std::size_t model, int truth,
                                   int pred, std::size_t first, std::size_t count) {
  std::vector<std::size_t> cell;
  for (std::size_t i = 0; i < s.truth.size(); ++i)
    if (s.truth[i] == truth && s.predicted[model][i] == pred) cell.push_back(i);
  nlohmann::json items = nlohmann::json::array();
  for (std::size_t k = first; k < std::min(cell.size(), first + count); ++k) {
    const std::size_t i = cell[k];
    nlohmann::json item = {{"sample", i}, {"truth", s.truth[i]}, {"pred", s.predicted[model][i]}};
    if (!s.ids.empty()) item["id"] = s.ids[i];
    if (s.probabilities) {
      const std::vector<double>& p = (*s.probabilities)[model][i];
      double expected = 0;
      for (std::size_t c = 0; c < p.size(); ++c) expected += p[c] * c / (p.size() - 1.0);
      item["p"] = p;
      item["E"] = expected;
    }
    items.push_back(std::move(item));
  }
  return {{"total", cell.size()}, {"items", std::move(items)}};
}

}  // namespace graspscope::exporting
