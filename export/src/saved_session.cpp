#include "graspscope/export/saved_session.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>

#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/core/npy.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "graspscope/render/camera_json.hpp"
#include "graspscope/render/depth_image_file.hpp"
#include "graspscope/sessions/grasp_json.hpp"
#include "sampler_edges_file.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;
namespace {

Eigen::Vector2d pixel(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>()};
}

// As strict as what `run` writes: K >= 2 probabilities (K the same for every candidate) that sum
// to 1, a class in 0 .. K-1 and a finite expected quality in [0, 1].
sessions::CemCandidate candidate_from(const nlohmann::json& c, const fs::path& path,
                                      std::size_t& classes) {
  sessions::CemCandidate out;
  out.id = c.at("id").get<std::uint64_t>();
  const std::string where = path.string() + ": candidate " + std::to_string(out.id);
  out.grasp = sessions::grasp_from_json(c.at("grasp"), where);
  out.quality.p = c.at("distribution").get<std::vector<double>>();
  out.quality.expected = c.at("expected").get<double>();
  out.quality.most_likely = c.at("class").get<int>();
  if (classes == 0) classes = out.quality.p.size();
  double sum = 0.0;
  bool probabilities = true;
  for (const double p : out.quality.p) {
    probabilities = probabilities && std::isfinite(p) && p >= 0 && p <= 1;
    sum += p;
  }
  if (out.quality.p.size() < 2 || out.quality.p.size() != classes || out.quality.p.size() > 1000 ||
      !probabilities || std::abs(sum - 1.0) > 1e-6)
    throw Error(where + ": distribution must be " + std::to_string(classes < 2 ? 2 : classes) +
                " or more probabilities summing to 1, as every candidate's");
  if (out.quality.most_likely < 0 || out.quality.most_likely >= static_cast<int>(classes))
    throw Error(where + ": class must be in 0.." + std::to_string(classes - 1));
  if (!std::isfinite(out.quality.expected) || out.quality.expected < 0 || out.quality.expected > 1)
    throw Error(where + ": expected must be a quality in [0, 1]");
  out.elite = c.at("elite").get<bool>();
  out.outlier = c.at("outlier").get<bool>();
  return out;
}

// A file the results name: a relative path inside their folder, never one elsewhere
// ("../../x", "/dev/zero").
fs::path beside(const fs::path& folder, const nlohmann::json& name, const fs::path& results) {
  const fs::path relative = name.get<std::string>();
  bool inside = !relative.empty() && relative.is_relative();
  for (const auto& part : relative) inside = inside && part != "..";
  if (!inside) throw_file_error(results, "names a file outside its folder: " + relative.string());
  return folder / relative;
}

// A float64 rows x cols grid from an .npy the results name.
cv::Mat read_grid(const fs::path& path, int rows, int cols) {
  const NpyArray a = read_npy(path);
  const std::vector<std::size_t> shape = {static_cast<std::size_t>(rows),
                                          static_cast<std::size_t>(cols)};
  if (a.type != NpyType::kFloat64 || a.shape != shape)
    throw_file_error(path, "expected a float64 " + std::to_string(rows) + " x " +
                               std::to_string(cols) + " array");
  cv::Mat m(rows, cols, CV_64FC1);
  std::memcpy(m.data, a.bytes.data(), a.bytes.size());
  return m;
}

// The iterations and the best candidate of one run of the CEM.
sessions::CemResult cem_from(const nlohmann::json& iterations, const nlohmann::json& best,
                             const fs::path& path) {
  sessions::CemResult cem;
  std::size_t classes = 0;
  for (const auto& it : iterations) {
    sessions::CemIteration iteration;
    iteration.index = it.at("index").get<int>();
    for (const auto& c : it.at("candidates"))
      iteration.candidates.push_back(candidate_from(c, path, classes));
    iteration.rejected_draws = it.at("rejected_draws").get<std::size_t>();
    iteration.unplaced = it.at("unplaced").get<std::size_t>();
    iteration.guard_kept_all = it.at("guard_kept_all").get<bool>();
    cem.iterations.push_back(std::move(iteration));
  }
  if (cem.iterations.empty()) throw_file_error(path, "iterations: empty");
  cem.best_iteration = best.at("iteration").get<std::size_t>();
  if (cem.best_iteration >= cem.iterations.size())
    throw_file_error(path, "best.iteration: no such iteration");
  const auto& candidates = cem.iterations[cem.best_iteration].candidates;
  const auto id = best.at("id").get<std::uint64_t>();
  const auto found =
      std::find_if(candidates.begin(), candidates.end(), [&](const auto& c) { return c.id == id; });
  if (found == candidates.end()) throw_file_error(path, "best.id: not among its iteration's");
  cem.best_index = static_cast<std::size_t>(found - candidates.begin());
  return cem;
}

}  // namespace

SavedSession read_saved_session(const fs::path& path) {
  SavedSession s;
  s.folder = path.parent_path();
  s.results = read_json_file(path);
  const nlohmann::json& r = s.results;
  if (!has_schema(r, "graspscope.results/1"))
    throw_file_error(path, "not a session's results.json (schema graspscope.results/1)");
  try {
    s.intrinsics = render::camera_from_json(r.at("camera"), path.string()).intrinsics;
    s.gripper = sessions::gripper_from_json(r.at("gripper"), path.string());
    s.depth = render::read_depth_image(beside(s.folder, r.at("frame").at("depth"), path),
                                       s.intrinsics, "the results' camera");
    if (const auto color = r.at("frame").find("color"); color != r.at("frame").end()) {
      const fs::path file = beside(s.folder, *color, path);
      const overlays::PngImage png = overlays::read_png_image(file);
      if (png.width != s.intrinsics.width || png.height != s.intrinsics.height)
        throw_file_error(file, "the colour image is not the camera's size");
      s.color = cv::Mat(png.height, png.width, CV_8UC3);
      for (int y = 0; y < png.height; ++y)
        for (int x = 0; x < png.width; ++x) {
          const overlays::Rgb c = png.at(x, y);
          s.color.at<cv::Vec3b>(y, x) = {c.b, c.g, c.r};
        }
    }
    s.cem = cem_from(r.at("iterations"), r.at("best"), path);
    s.scorer_name = r.at("scorer").at("name").get<std::string>();
    if (const nlohmann::json& c = r.at("comparison"); !c.is_null())
      s.comparison.emplace(c.at("scorer").at("name").get<std::string>(),
                           cem_from(c.at("iterations"), c.at("best"), path));
    for (const auto& c : s.cem.iterations.front().candidates) s.sample.grasps.push_back(c.grasp);
    const nlohmann::json& sampler = r.at("sampler");
    s.sample.diagnostics.edge_pixels = sampler.value("edge_pixels", std::size_t{0});
    if (const auto edges = sampler.find("edges"); edges != sampler.end() && edges->is_string()) {
      s.sample.edges = read_sampler_edges_file(beside(s.folder, *edges, path));
    }
    if (const nlohmann::json& f = r.at("grasp_function"); !f.is_null()) {
      sessions::GraspFunction gf;
      gf.step = f.at("step").get<int>();
      if (gf.step < 1) throw_file_error(path, "grasp_function.step must be at least 1 pixel");
      gf.origin = pixel(f.at("origin"));
      const int rows = f.at("rows").get<int>(), cols = f.at("cols").get<int>();
      const nlohmann::json& files = f.at("files");
      gf.raw = read_grid(beside(s.folder, files.at("raw"), path), rows, cols);
      gf.smoothed = read_grid(beside(s.folder, files.at("smoothed"), path), rows, cols);
      gf.angle = read_grid(beside(s.folder, files.at("angle"), path), rows, cols);
      gf.grasp_depth = f.at("grasp_depth").get<double>();
      gf.sigma_px = f.at("sigma_px").get<double>();
      gf.grasps_scored = f.at("grasps_scored").get<std::size_t>();
      gf.raw_peak = pixel(f.at("raw_peak").at("pixel"));
      gf.raw_peak_value = f.at("raw_peak").at("expected").get<double>();
      gf.smoothed_peak = pixel(f.at("smoothed_peak").at("pixel"));
      gf.smoothed_peak_value = f.at("smoothed_peak").at("expected").get<double>();
      s.grasp_function = std::move(gf);
    }
  } catch (const nlohmann::json::exception& e) {
    throw_file_error(path, std::string("not a complete graspscope.results/1 file: ") + e.what());
  }
  return s;
}

}  // namespace graspscope::exporting
