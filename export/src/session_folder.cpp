#include "graspscope/export/session_folder.hpp"

#include <algorithm>
#include <chrono>
#include <functional>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/core/npy.hpp"
#include "graspscope/core/parallel.hpp"
#include "graspscope/export/frame_files.hpp"
#include "graspscope/export/session_figures.hpp"
#include "sampler_edges_file.hpp"
#include "session_report.hpp"
#include "session_results_json.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void write_grid(const cv::Mat& grid, const fs::path& path) {
  GS_CHECK(grid.type() == CV_64FC1 && grid.isContinuous(), "float64 grid");
  write_npy(path, NpyType::kFloat64,
            {static_cast<std::size_t>(grid.rows), static_cast<std::size_t>(grid.cols)}, grid.data);
}

// The frame files; returns results.json's "files", naming them.
nlohmann::json write_frame(const sessions::SessionResults& r, const fs::path& out,
                           Manifest& manifest) {
  const bool frame_files = r.spec.outputs.frame_files;
  FrameFileOptions frame_options;
  frame_options.formats =
      RenderFormats::parse(frame_files ? "npy,png,color,mask,camera" : "npy,mask");
  write_frame_files(r.frame, r.built.scene, out, "", frame_options, manifest);
  nlohmann::json files = {{"frame", {{"depth", "depth.npy"}, {"mask", "mask.npy"}}}};
  if (frame_files) files["frame"]["color"] = "color.png";
  return files;
}

void write_sampler_edges(const std::vector<sessions::EdgePoint>& points, const fs::path& out,
                         Manifest& manifest, nlohmann::json& files) {
  write_sampler_edges_file(points, out / kSamplerEdgesFile);
  manifest.add("sampler_edges.npy", "the sampler's edge points: N x 4 float64 x, y, nx, ny");
  files["sampler_edges"] = "sampler_edges.npy";
}

void write_grasp_function_grids(const sessions::GraspFunction& f, const fs::path& out,
                                Manifest& manifest, nlohmann::json& files) {
  write_grid(f.raw, out / "grasp_function_raw.npy");
  write_grid(f.smoothed, out / "grasp_function_smoothed.npy");
  write_grid(f.angle, out / "grasp_function_angle.npy");
  manifest.add("grasp_function_raw.npy", "E of the best angle per grid cell, float64 rows x cols");
  manifest.add("grasp_function_smoothed.npy", "the same smoothed by the pose-uncertainty kernel");
  manifest.add("grasp_function_angle.npy", "the best jaw angle per grid cell, radians");
  files["grasp_function"] = {{"raw", "grasp_function_raw.npy"},
                             {"smoothed", "grasp_function_smoothed.npy"},
                             {"angle", "grasp_function_angle.npy"}};
}

SessionFigureData figure_data(const sessions::SessionResults& r) {
  SessionFigureData data;
  data.depth = r.frame.depth;
  data.color = r.frame.color;
  data.intrinsics = r.built.scene.intrinsics;
  data.gripper = r.spec.gripper;
  data.cem = &r.cem;
  data.sample = r.sample.edges.empty() ? nullptr : &r.sample;
  data.grasp_function = r.grasp_function ? &*r.grasp_function : nullptr;
  data.kernel_sigma = r.spec.grasp_function.sigma;
  data.include_off_object = r.spec.grasp_function.include_off_object;
  data.scorer_name = r.spec.scorer.display_name();
  data.analytic_scorer = r.spec.scorer.kind == sessions::ScorerKind::kAnalytic;
  return data;
}

// Every figure of the session in every format asked for, and as PNG for the report; returns the
// PNGs with their captions.
std::vector<ReportFigure> write_figures(const sessions::SessionResults& r, const fs::path& out,
                                        Manifest& manifest) {
  const sessions::SessionSpec& spec = r.spec;
  const SessionFigureData data = figure_data(r);
  FigureStyle style;
  style.colormap = spec.outputs.quality_cmap;
  style.dpi = spec.outputs.dpi;
  const std::vector<std::pair<SessionFigure, const char*>> kinds = {
      {SessionFigure::kGrasps,
       "the final candidates on the depth image coloured by E, best highlighted"},
      {SessionFigure::kCem,
       "CEM snapshots: every iteration's candidates, elites marked (Figure 5.4)"},
      {SessionFigure::kHeatmap, "the grasp function, raw and smoothed, peaks marked (Figure 3.5)"},
      {SessionFigure::kSection,
       "the raw and smoothed grasp function along the grid row through the smoothed peak "
       "(Figure 3.5)"},
      {SessionFigure::kSampling, "sampling stages: edges, edge normals, seeds (Figure 5.1)"},
      {SessionFigure::kCrops,
       "aligned crops of the best candidates with class and E (Figure 5.2)"}};
  std::vector<std::string> formats = spec.outputs.formats;
  if (std::find(formats.begin(), formats.end(), "png") == formats.end()) formats.push_back("png");
  // The figures are drawn on all cores, each into its own files, and listed in this order.
  struct Figure {
    std::string stem, caption;
    std::function<void(const fs::path&)> draw;
  };
  std::vector<Figure> drawn;
  for (const auto& [kind, caption] : kinds) {
    if ((kind == SessionFigure::kHeatmap || kind == SessionFigure::kSection) &&
        data.grasp_function == nullptr)
      continue;
    if (kind == SessionFigure::kSampling && data.sample == nullptr) continue;
    drawn.push_back({session_figure_name(kind), caption, [&, kind = kind](const fs::path& p) {
                       write_session_figure(kind, data, style, p);
                     }});
  }
  if (!r.frame.color.empty()) {
    FigureStyle on_color = style;
    on_color.on_color = true;
    drawn.push_back({"grasps_color",
                     "the final candidates on the colour image coloured by E (Figure 3.4)",
                     [&, on_color](const fs::path& p) {
                       write_session_figure(SessionFigure::kGrasps, data, on_color, p);
                     }});
  }
  if (r.comparison) {
    std::vector<std::string> names = {spec.scorer.display_name(), r.comparison->name};
    drawn.push_back({"compare",
                     "the two scorers through the CEM from the same seeds (Figures 5.7, 5.8)",
                     [&, names](const fs::path& p) {
                       write_comparison_figure(data, names, {&r.cem, &r.comparison->cem}, style, p);
                     }});
  }
  parallel_for(drawn.size() * formats.size(), [&](std::size_t i) {
    const Figure& figure = drawn[i / formats.size()];
    figure.draw(out / (figure.stem + "." + formats[i % formats.size()]));
  });
  std::vector<ReportFigure> figures;
  for (const Figure& figure : drawn) {
    for (const auto& format : formats) manifest.add(figure.stem + "." + format, figure.caption);
    figures.push_back({out / (figure.stem + ".png"), figure.caption});
  }
  return figures;
}

// {"stages": [{"stage", "seconds"}], "total_seconds"}: timings.json.
nlohmann::json timings_json(const std::vector<sessions::StageTiming>& timings) {
  nlohmann::json stages = nlohmann::json::array();
  double total = 0.0;
  for (const auto& t : timings) {
    stages.push_back({{"stage", t.stage}, {"seconds", t.seconds}});
    total += t.seconds;
  }
  return {{"stages", stages}, {"total_seconds", total}};
}

}  // namespace

SessionFolder write_session_folder(const sessions::SessionResults& r, const fs::path& out,
                                   Manifest& manifest) {
  SessionFolder folder;
  folder.timings = r.timings;
  Clock::time_point start = Clock::now();
  create_output_folder(out);
  manifest.begin(out);
  nlohmann::json files = write_frame(r, out, manifest);
  if (!r.sample.edges.empty()) write_sampler_edges(r.sample.edges, out, manifest, files);
  if (r.grasp_function) write_grasp_function_grids(*r.grasp_function, out, manifest, files);
  const std::string session_text = sessions::session_yaml(r.spec);
  write_file_atomically(
      out / "session.yaml",
      "# The session as run: every key resolved, paths absolute.\n" + session_text);
  manifest.add("session.yaml", "the session as run (every key resolved)");
  const nlohmann::json results = session_results_json(r, files);
  write_json_file(out / "results.json", results);
  manifest.add("results.json", "graspscope.results/1: every CEM iteration, the best grasp");
  folder.results = out / "results.json";
  folder.timings.push_back({"results", seconds_since(start)});

  // Figures: PNG always (the report embeds them), SVG and PDF copies as asked.
  start = Clock::now();
  const std::vector<ReportFigure> figures = write_figures(r, out, manifest);
  folder.timings.push_back({"figures", seconds_since(start)});

  // The report reads the folder back as the viewer does; its timings stay in timings.json, so
  // that the same session gives the same report.
  start = Clock::now();
  write_file_atomically(out / "report.html",
                        session_report_html(out / "results.json", session_text, figures));
  manifest.add("report.html", "the session in the viewer, offline: slider, layers, figures");
  folder.report = out / "report.html";
  folder.timings.push_back({"report", seconds_since(start)});
  write_json_file(out / "timings.json", timings_json(folder.timings));
  manifest.add("timings.json", "seconds per stage (not part of results.json: they vary)");
  manifest.write(out);
  return folder;
}

}  // namespace graspscope::exporting
