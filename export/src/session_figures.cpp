#include "graspscope/export/session_figures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "fit_to_style.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/cem_figure.hpp"
#include "graspscope/overlays/crop_montage.hpp"
#include "graspscope/overlays/cross_section_figure.hpp"
#include "graspscope/overlays/figure_size.hpp"
#include "graspscope/overlays/grasp_function_figure.hpp"
#include "graspscope/overlays/quality_figure.hpp"
#include "graspscope/overlays/sampling_figure.hpp"
#include "graspscope/sessions/grasp_crop.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;
namespace {

constexpr int kMontageColumns = 8, kMontageRows = 3;
constexpr std::size_t kMontageCrops = kMontageColumns * kMontageRows;
constexpr double kMinCellPt = 54;  // a crop's side at a paper's size at least, points
constexpr char kMontageTitle[] =
    "the best candidates: aligned 32 x 32 crops, jaw axis along x, jaws in orange";

// fit_to_style with the most panels a row, from columns down to 1, whose titles fit style's size
// (a figure widens for its text, which fit_to_size finds too wide): the panels wrap into rows
// rather than their text shrinking. Where none fits, the error names the smallest size of the
// layout that needs the least: one panel a row for a width, all in a row for a width and height.
template <typename LayoutOf>
void fit_panels_to_style(int& columns, double& knob, const LayoutOf& layout_of,
                         const FigureStyle& style) {
  const double own = knob;
  const int most = columns;
  std::string first_error;
  for (;; --columns) {
    knob = own;
    try {
      fit_to_style(knob, layout_of, style);
      return;
    } catch (const Error& e) {
      if (columns == most) first_error = e.what();
      if (columns <= 1) {
        if (style.size.size() == 2) throw Error(first_error);
        throw;
      }
    }
  }
}

// The sampling figure at style's size, its panels wrapping into rows where needed.
void write_sampling(const cv::Mat& depth, const sessions::AntipodalSample& sample,
                    const std::vector<bool>& in_collision, const render::CameraIntrinsics& k,
                    const sessions::Gripper& gripper, const FigureStyle& style,
                    const fs::path& out) {
  overlays::SamplingFigureOptions s;
  s.dpi = style.dpi;
  s.font_pt = style.font_pt;
  fit_panels_to_style(
      s.columns, s.width_in,
      [&] { return overlays::sampling_figure_layout(depth, sample, in_collision, s); }, style);
  overlays::write_sampling_figure(depth, sample, in_collision, k, gripper, s, out);
}

overlays::CrossSectionLine line_of(const FigureStyle& style) {
  return style.section_column >= 0 ? overlays::CrossSectionLine{false, style.section_column}
                                   : overlays::CrossSectionLine{true, style.section_row};
}

overlays::CrossSectionFigureOptions section_options(const SessionFigureData& d,
                                                    const FigureStyle& style, const fs::path& out) {
  if (d.grasp_function == nullptr)
    throw_file_error(out, "the session has no grasp function (grasp_function.enabled)");
  overlays::CrossSectionFigureOptions x;
  x.dpi = style.dpi;
  x.font_pt = style.font_pt;
  x.e_name = d.analytic_scorer ? "nominal E" : "network E";
  x.sigma_m = d.kernel_sigma;
  x.line = line_of(style);
  return x;
}

overlays::CemFigureOptions cem_options(const FigureStyle& style) {
  overlays::CemFigureOptions c;
  c.colormap = style.colormap;
  c.dpi = style.dpi;
  c.font_pt = style.font_pt;
  c.range = style.range;
  c.ids = style.ids;
  return c;
}

// A CEM figure fitted to style.size by its page's width, from its own: its panels wrap into rows
// as the page narrows.
template <typename LayoutOf>
void fit_cem_to_style(overlays::CemFigureOptions& c, const LayoutOf& layout_of,
                      const FigureStyle& style) {
  if (style.size.empty()) return;
  c.width_in = layout_of().width_pt / overlays::kPointsPerInch;
  if (style.size.size() == 2) c.height_in = style.size[1];
  const double own = c.width_in;
  try {
    fit_to_style(c.width_in, layout_of, style);
  } catch (const Error&) {
    if (style.size.size() != 2) throw;
    // Narrower pages wrap their panels into more rows and grow taller: the page that holds the
    // text at W,H is the least tall of those up to W wide (tried down to an inch).
    overlays::PageSize least{0, 1e30};
    for (double w = style.size[0]; w >= 1; w *= 0.95) {
      c.width_in = w;
      const auto page = layout_of();
      if (page.height_pt < least.height_pt) least = {page.width_pt, page.height_pt};
    }
    c.width_in = own;
    char text[200];
    std::snprintf(text, sizeof text,
                  "size: the figure's text and margins do not fit %g x %g in; the smallest size "
                  "that holds them is %g,%g",
                  style.size[0], style.size[1],
                  std::ceil(least.width_pt / overlays::kPointsPerInch * 10) / 10,
                  std::ceil(least.height_pt / overlays::kPointsPerInch * 10) / 10);
    throw Error(text);
  }
}

// The iteration the grasps figure draws: style.iteration's, or the last. Error naming out and
// the range there is.
const sessions::CemIteration& drawn_iteration(const sessions::CemResult& cem,
                                              const FigureStyle& style, const fs::path& out) {
  if (!style.iteration) return cem.iterations.back();
  if (*style.iteration >= cem.iterations.size())
    throw_file_error(out, "--iteration " + std::to_string(*style.iteration) +
                              " is out of range: the run has iterations 0 (the seeds) to " +
                              std::to_string(cem.iterations.size() - 1));
  return cem.iterations[*style.iteration];
}

// The best candidates of the whole run, best first (ties to the lower id).
std::vector<const sessions::CemCandidate*> best_candidates(const sessions::CemResult& cem) {
  std::vector<const sessions::CemCandidate*> all;
  for (const auto& it : cem.iterations)
    for (const auto& c : it.candidates) all.push_back(&c);
  std::sort(all.begin(), all.end(),
            [](const auto* a, const auto* b) { return sessions::ranks_above(*a, *b); });
  return all;
}

// The crops of the best candidates, their captions and their jaws in crop pixels.
struct Montage {
  std::vector<cv::Mat> crops;
  std::vector<std::string> captions;
  std::vector<std::array<Eigen::Vector2d, 2>> jaws;
};

Montage montage_of(const SessionFigureData& d, std::size_t count) {
  Montage m;
  std::vector<const sessions::CemCandidate*> best = best_candidates(*d.cem);
  if (best.size() > count) best.resize(count);
  for (const auto* c : best) {
    const sessions::GraspCrop crop = sessions::crop_grasp(d.depth, c->grasp);
    m.crops.push_back(crop.depth);
    const auto tips = c->grasp.endpoints(d.intrinsics);
    m.jaws.push_back({crop.transform.to_crop(tips[0]), crop.transform.to_crop(tips[1])});
    char text[64];
    std::snprintf(text, sizeof text, "#%llu class %d\nE %.2f",
                  static_cast<unsigned long long>(c->id), c->quality.most_likely,
                  c->quality.expected);
    m.captions.emplace_back(text);
  }
  return m;
}

// The montage at style's size: at a paper's, the most columns (kMontageColumns at most, with
// kMontageRows rows of crops) that fit it with cells that hold their captions' lines and are
// kMinCellPt wide: fewer, larger crops rather than smaller text.
void write_montage(const SessionFigureData& d, const FigureStyle& style, const fs::path& out) {
  overlays::CropMontageOptions c;
  c.dpi = style.dpi;
  c.font_pt = style.font_pt;
  Montage m = montage_of(d, kMontageCrops);
  c.jaws = m.jaws;
  for (int columns = kMontageColumns; !style.size.empty(); --columns) {
    c.columns = columns;
    c.cell_in = overlays::CropMontageOptions{}.cell_in;
    m = montage_of(d, static_cast<std::size_t>(columns) * kMontageRows);
    c.jaws = m.jaws;
    const auto layout = [&] {
      return overlays::crop_montage_layout(m.crops, m.captions, kMontageTitle, c);
    };
    try {
      fit_to_style(c.cell_in, layout, style);
    } catch (const Error&) {
      if (columns == 1) throw;  // the size holds no column: the error names the least width
      continue;
    }
    if (columns == 1 || (c.cell_in * overlays::kPointsPerInch >= kMinCellPt &&
                         c.cell_in * overlays::kPointsPerInch >= layout().caption_width_pt))
      break;
  }
  overlays::write_crop_montage(m.crops, m.captions, kMontageTitle, c, out);
}

}  // namespace

SessionFigureData session_figure_data(const SavedSession& s) {
  SessionFigureData data;
  data.depth = s.depth;
  data.color = s.color;
  data.intrinsics = s.intrinsics;
  data.gripper = s.gripper;
  data.cem = &s.cem;
  data.sample = s.sample.edges.empty() ? nullptr : &s.sample;
  data.grasp_function = s.grasp_function ? &*s.grasp_function : nullptr;
  const nlohmann::json gf =
      s.results.value("/session/grasp_function"_json_pointer, nlohmann::json::object());
  if (const auto sigma = gf.find("sigma"); sigma != gf.end() && sigma->is_number())
    data.kernel_sigma = sigma->get<double>();
  if (const auto off = gf.find("include_off_object"); off != gf.end() && off->is_boolean())
    data.include_off_object = off->get<bool>();
  data.scorer_name = s.scorer_name;
  data.analytic_scorer =
      s.results.value("/scorer/kind"_json_pointer, std::string("analytic")) == "analytic";
  return data;
}

const char* session_figure_name(SessionFigure figure) {
  switch (figure) {
    case SessionFigure::kGrasps:
      return "grasps";
    case SessionFigure::kSampling:
      return "sampling";
    case SessionFigure::kCem:
      return "cem";
    case SessionFigure::kHeatmap:
      return "heatmap";
    case SessionFigure::kSeeds:
      return "seeds";
    case SessionFigure::kCrops:
      return "crops";
    case SessionFigure::kSection:
      break;
  }
  return "section";
}

SessionFigure parse_session_figure(const std::string& name) {
  for (const SessionFigure f : {SessionFigure::kGrasps, SessionFigure::kSampling,
                                SessionFigure::kCem, SessionFigure::kHeatmap, SessionFigure::kCrops,
                                SessionFigure::kSeeds, SessionFigure::kSection})
    if (name == session_figure_name(f)) return f;
  throw Error("unknown figure '" + name +
              "' (expected grasps, sampling, cem, heatmap, crops, seeds or section)");
}

void write_session_figure(SessionFigure figure, const SessionFigureData& d,
                          const FigureStyle& style, const fs::path& out) {
  GS_CHECK(d.cem != nullptr && !d.cem->iterations.empty(), "a session's CEM result");
  const auto& k = d.intrinsics;
  switch (figure) {
    case SessionFigure::kGrasps: {
      const sessions::CemIteration& last = drawn_iteration(*d.cem, style, out);
      std::vector<sessions::Grasp2D> grasps;
      std::vector<double> e;
      for (const auto& c : last.candidates) {
        grasps.push_back(c.grasp);
        e.push_back(c.quality.expected);
      }
      overlays::QualityFigureOptions q;
      q.colormap = style.colormap;
      q.dpi = style.dpi;
      q.glyph = style.glyph;
      q.font_pt = style.font_pt;
      q.range = style.range;
      if (style.class_labels)
        for (const auto& c : last.candidates) q.classes.push_back(c.quality.most_likely);
      if (style.ids)
        for (const auto& c : last.candidates) q.ids.push_back(c.id);
      if (style.on_color) {
        if (d.color.empty())
          throw_file_error(out, "the session has no colour image (outputs.frame_files)");
        q.color = d.color;
      }
      const bool final_one = &last == &d.cem->iterations.back();
      q.title = last.index == 0 ? std::to_string(grasps.size()) + " seeds coloured by E"
                                : (final_one ? std::string("final iteration: ")
                                             : "iteration " + std::to_string(last.index) + ": ") +
                                      std::to_string(grasps.size()) + " candidates coloured by E";
      fit_to_style(
          q.width_in, [&] { return overlays::quality_figure_layout(d.depth, grasps, k, q, e); },
          style);
      overlays::write_quality_figure(d.depth, grasps, e, k, d.gripper, q, out);
      return;
    }
    case SessionFigure::kSeeds: {
      const sessions::CemIteration& seeds = d.cem->iterations.front();
      std::vector<sessions::Grasp2D> grasps;
      std::vector<double> e;
      overlays::QualityFigureOptions q;
      q.colormap = style.colormap;
      q.dpi = style.dpi;
      q.glyph = style.glyph;
      q.font_pt = style.font_pt;
      q.color_by_class = true;
      q.highlight_best = false;
      for (const auto& c : seeds.candidates) {
        grasps.push_back(c.grasp);
        e.push_back(c.quality.expected);
        q.classes.push_back(c.quality.most_likely);
        q.class_count = std::max(q.class_count, static_cast<int>(c.quality.p.size()));
        if (style.ids) q.ids.push_back(c.id);
      }
      q.title = std::to_string(grasps.size()) + " seeds coloured by their most likely class";
      fit_to_style(
          q.width_in, [&] { return overlays::quality_figure_layout(d.depth, grasps, k, q, e); },
          style);
      overlays::write_quality_figure(d.depth, grasps, e, k, d.gripper, q, out);
      return;
    }
    case SessionFigure::kCem: {
      overlays::CemFigureOptions c = cem_options(style);
      fit_cem_to_style(
          c, [&] { return overlays::cem_figure_layout(d.depth, *d.cem, k, d.gripper, c); }, style);
      overlays::write_cem_figure(d.depth, *d.cem, k, d.gripper, c, out);
      return;
    }
    case SessionFigure::kHeatmap: {
      if (d.grasp_function == nullptr)
        throw_file_error(out, "the session has no grasp function (grasp_function.enabled)");
      overlays::GraspFunctionFigureOptions h;
      h.colormap = style.colormap;
      h.dpi = style.dpi;
      h.font_pt = style.font_pt;
      h.sigma_m = d.kernel_sigma;
      h.include_off_object = d.include_off_object;
      h.e_name = d.analytic_scorer ? "nominal E" : "network E";
      const sessions::CemCandidate& best = d.cem->best();
      char label[160];
      std::snprintf(label, sizeof label, "CEM best, %s: E %.2f", d.scorer_name.c_str(),
                    best.quality.expected);
      h.best = overlays::MarkedGrasp{best.grasp.center, label};
      fit_panels_to_style(
          h.columns, h.width_in,
          [&] { return overlays::grasp_function_figure_layout(d.depth, *d.grasp_function, h); },
          style);
      overlays::write_grasp_function_figure(d.depth, *d.grasp_function, k, h, out);
      return;
    }
    case SessionFigure::kSampling:
      if (d.sample == nullptr || d.sample->edges.empty())
        throw_file_error(out, "the session's seeds were not sampled (sampler.grasps)");
      write_sampling(d.depth, *d.sample, {}, k, d.gripper, style, out);
      return;
    case SessionFigure::kCrops:
      write_montage(d, style, out);
      return;
    case SessionFigure::kSection: {
      overlays::CrossSectionFigureOptions x = section_options(d, style, out);
      fit_to_style(
          x.width_in, [&] { return overlays::cross_section_figure_layout(*d.grasp_function, x); },
          style);
      overlays::write_cross_section_figure(*d.grasp_function, x, out);
      return;
    }
  }
}

nlohmann::json section_json(const SessionFigureData& d, const FigureStyle& style) {
  if (d.grasp_function == nullptr)
    throw Error("the session has no grasp function (grasp_function.enabled)");
  const overlays::CrossSection s = overlays::cross_section(*d.grasp_function, line_of(style));
  const auto values = [](const std::vector<double>& v) {
    nlohmann::json list = nlohmann::json::array();
    for (const double e : v)
      list.push_back(std::isfinite(e) ? nlohmann::json(e) : nlohmann::json());
    return list;
  };
  return {{"along", s.line.along_row ? "row" : "column"},
          {"index", s.line.index},
          {"across", s.across},
          {"position", s.position},
          {"raw", values(s.raw)},
          {"smoothed", values(s.smoothed)}};
}

void write_sample_figure(const SavedSample& s, const FigureStyle& style, const fs::path& out) {
  write_sampling(s.depth, s.sample, s.grasps.in_collision, s.grasps.intrinsics, s.grasps.gripper,
                 style, out);
}

void write_comparison_figure(const SessionFigureData& d, const std::vector<std::string>& names,
                             const std::vector<const sessions::CemResult*>& runs,
                             const FigureStyle& style, const fs::path& out) {
  overlays::CemFigureOptions c = cem_options(style);
  fit_cem_to_style(
      c,
      [&] {
        return overlays::cem_comparison_layout(d.depth, runs, d.intrinsics, d.gripper, c, names);
      },
      style);
  overlays::write_cem_comparison_figure(d.depth, names, runs, d.intrinsics, d.gripper, c, out);
}

}  // namespace graspscope::exporting
