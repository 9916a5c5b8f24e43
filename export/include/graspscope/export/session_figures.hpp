// The figures of a session, drawn from its results (in memory after a run, or read back from its
// folder): one place that knows each kind, for `run`, `demo` and `graspscope figure`.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/export/export.hpp"
#include "graspscope/export/figure_style.hpp"
#include "graspscope/export/saved_sample.hpp"
#include "graspscope/export/saved_session.hpp"
#include "graspscope/sessions/antipodal_sampler.hpp"
#include "graspscope/sessions/cem.hpp"
#include "graspscope/sessions/grasp_function.hpp"
#include "graspscope/sessions/gripper.hpp"

namespace graspscope::exporting {

// kSeeds: the seeds coloured by their most likely class (Figure 5.3); kSection: the grasp
// function along one grid line (Figure 3.5).
enum class SessionFigure { kGrasps, kSampling, kCem, kHeatmap, kCrops, kSeeds, kSection };
// "grasps", "sampling", "cem", "heatmap", "crops", "seeds", "section"; parse: Error listing them.
GRASPSCOPE_EXPORT_API const char* session_figure_name(SessionFigure figure);
GRASPSCOPE_EXPORT_API SessionFigure parse_session_figure(const std::string& name);

struct SessionFigureData {
  cv::Mat depth;  // H x W float32 metres
  cv::Mat color;  // H x W 8-bit BGR, or empty
  render::CameraIntrinsics intrinsics;
  sessions::Gripper gripper;
  const sessions::CemResult* cem = nullptr;
  const sessions::AntipodalSample* sample = nullptr;  // the seeds and the sampler's edges
  const sessions::GraspFunction* grasp_function = nullptr;
  double kernel_sigma = 0.005;  // metres, as the grasp function was smoothed
  bool include_off_object = true;
  // The scorer, for the legends: its name, and whether it is the analytic metric (which scores
  // the grasp function's grid by the nominal grasp, without uncertainty) or a network.
  std::string scorer_name;
  bool analytic_scorer = true;
};

// A saved session's figure data: its images, camera, gripper, run, seeds and grasp function, with
// the grasp function's settings as results.json saved them (the defaults where it has none).
// Points into saved, which must outlive it.
GRASPSCOPE_EXPORT_API SessionFigureData session_figure_data(const SavedSession& saved);

// Writes one figure as PNG, SVG or PDF by out's extension. Error naming out for another
// extension or missing data (a session without a grasp function, without sampled seeds).
GRASPSCOPE_EXPORT_API void write_session_figure(SessionFigure figure, const SessionFigureData& data,
                                                const FigureStyle& style,
                                                const std::filesystem::path& out);

// The sampling figure of a `sample` folder: its edges, normals and grasps, free and colliding
// ones apart where grasps.json has the collisions. Error naming out for another extension.
GRASPSCOPE_EXPORT_API void write_sample_figure(const SavedSample& sample, const FigureStyle& style,
                                               const std::filesystem::path& out);

// The cells the section figure draws at style's section_row / section_column, as JSON: "along"
// ("row" or "column"), "index", "across" (the line's image pixel), "position" (pixels along it),
// "raw" and "smoothed" (null where NaN). Error without a grasp function or for a line outside it.
GRASPSCOPE_EXPORT_API nlohmann::json section_json(const SessionFigureData& data,
                                                  const FigureStyle& style);

// Sessions on one scene through the CEM side by side (Figures 5.7, 5.8), one row per run.
GRASPSCOPE_EXPORT_API void write_comparison_figure(
    const SessionFigureData& data, const std::vector<std::string>& names,
    const std::vector<const sessions::CemResult*>& runs, const FigureStyle& style,
    const std::filesystem::path& out);

}  // namespace graspscope::exporting
