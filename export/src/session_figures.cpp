#include "graspscope/export/session_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/cem_figure.hpp"
#include "graspscope/overlays/crop_montage.hpp"
#include "graspscope/overlays/grasp_function_figure.hpp"
#include "graspscope/overlays/quality_figure.hpp"
#include "graspscope/overlays/sampling_figure.hpp"
#include "graspscope/sessions/grasp_crop.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kMontageCrops = 24;

// Draws at a width knob in inches (the figure's width, or one panel's).
using Draw = std::function<void(double knob, const fs::path& out)>;

// When nothing fits the size asked.
std::string size_error(const FigureStyle& style) {
  char size[64];
  if (style.size.size() == 2)
    std::snprintf(size, sizeof size, "%g x %g", style.size[0], style.size[1]);
  else
    std::snprintf(size, sizeof size, "%g", style.size[0]);
  return std::string("size: the figure does not fit ")
      .append(size)
      .append(" in: its text and margins alone are larger");
}

void draw_to_size(const Draw& draw, double knob, const FigureStyle& style, const fs::path& out) {
  if (style.size.empty()) return draw(knob, out);
  if (style.size.size() > 2 || !(style.size[0] > 0) ||
      (style.size.size() == 2 && !(style.size[1] > 0)))
    throw Error("size: expected W or W,H in inches, positive");
  // How far the figure drawn at knob k overshoots the size, max(w / W, h / H) - 1, found by
  // drawing; it fits at 0.2 % over or less. Text keeps its size in points, so this is affine in
  // k only nearly, and it steps where a legend wraps: a secant search from the figure's own knob,
  // then halving between the largest knob found to fit and the smallest found not to.
  const fs::path probe = out.parent_path() / (".graspscope-size-" + out.stem().string() + ".png");
  struct RemovedAtTheEnd {  // the probe, however this returns
    const fs::path& file;
    ~RemovedAtTheEnd() {
      std::error_code ignored;
      fs::remove(file, ignored);
    }
  } probe_guard{probe};
  constexpr double kFits = 0.002, kClose = 0.005;
  double fit = 0, fit_overshoot = -1, too_big = 0;  // knobs: 0 until found
  const auto try_knob = [&](double k) {
    draw(k, probe);
    const overlays::PngImage image = overlays::read_png_image(probe);
    double ratio = image.width / style.dpi / style.size[0];
    if (style.size.size() == 2) ratio = std::max(ratio, image.height / style.dpi / style.size[1]);
    const double overshoot = ratio - 1;
    if (overshoot <= kFits && k > fit) fit = k, fit_overshoot = overshoot;
    if (overshoot > kFits && (too_big == 0 || k < too_big)) too_big = k;
    return overshoot;
  };
  double k0 = knob, g0 = try_knob(k0);
  double k1 = k0 / (1 + g0);
  for (int pass = 0; pass < 6 && fit_overshoot < -kClose; ++pass) {
    const double g1 = try_knob(k1);
    if (g1 == g0) break;
    const double next = k1 - g1 * (k1 - k0) / (g1 - g0);
    k0 = k1, g0 = g1;
    k1 = next > 0 ? next : k1 / (1 + g1);
  }
  for (int pass = 0; fit == 0; ++pass) {  // nothing fits yet: smaller until something does
    if (pass == 8) throw Error(size_error(style));
    k1 = (too_big > 0 ? too_big : knob) / 2;
    try_knob(k1);
  }
  for (int pass = 0; pass < 12 && fit_overshoot < -kClose && too_big > fit * (1 + kFits); ++pass)
    try_knob((fit + too_big) / 2);
  draw(fit, out);
}

// The CEM figures, whose size knob is a panel's width.
void draw_cem_to_size(
    const FigureStyle& style, const fs::path& out,
    const std::function<void(const overlays::CemFigureOptions&, const fs::path&)>& draw) {
  overlays::CemFigureOptions c;
  c.colormap = style.colormap;
  c.dpi = style.dpi;
  draw_to_size(
      [&](double w, const fs::path& p) {
        c.panel_width_in = w;
        draw(c, p);
      },
      c.panel_width_in, style, out);
}

// The best candidates of the whole run, best first (ties to the lower id).
std::vector<const sessions::CemCandidate*> best_candidates(const sessions::CemResult& cem) {
  std::vector<const sessions::CemCandidate*> all;
  for (const auto& it : cem.iterations)
    for (const auto& c : it.candidates) all.push_back(&c);
  std::sort(all.begin(), all.end(),
            [](const auto* a, const auto* b) { return sessions::ranks_above(*a, *b); });
  if (all.size() > kMontageCrops) all.resize(kMontageCrops);
  return all;
}

void write_crops(const SessionFigureData& d, const overlays::CropMontageOptions& o,
                 const fs::path& out) {
  std::vector<cv::Mat> crops;
  std::vector<std::string> captions;
  for (const auto* c : best_candidates(*d.cem)) {
    crops.push_back(sessions::crop_grasp(d.depth, c->grasp).depth);
    char text[64];
    std::snprintf(text, sizeof text, "#%llu: class %d\nE = %.2f",
                  static_cast<unsigned long long>(c->id), c->quality.most_likely,
                  c->quality.expected);
    captions.emplace_back(text);
  }
  overlays::write_crop_montage(
      crops, captions, "the best candidates: aligned 32 x 32 crops, jaw axis along x", o, out);
}

}  // namespace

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
    case SessionFigure::kCrops:
      break;
  }
  return "crops";
}

SessionFigure parse_session_figure(const std::string& name) {
  for (const SessionFigure f :
       {SessionFigure::kGrasps, SessionFigure::kSampling, SessionFigure::kCem,
        SessionFigure::kHeatmap, SessionFigure::kCrops})
    if (name == session_figure_name(f)) return f;
  throw Error("unknown figure '" + name + "' (expected grasps, sampling, cem, heatmap or crops)");
}

void write_session_figure(SessionFigure figure, const SessionFigureData& d,
                          const FigureStyle& style, const fs::path& out) {
  GS_CHECK(d.cem != nullptr && !d.cem->iterations.empty(), "a session's CEM result");
  const auto& k = d.intrinsics;
  switch (figure) {
    case SessionFigure::kGrasps: {
      const sessions::CemIteration& last = d.cem->iterations.back();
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
      if (style.class_labels)
        for (const auto& c : last.candidates) q.classes.push_back(c.quality.most_likely);
      if (style.on_color) {
        if (d.color.empty())
          throw_file_error(out, "the session has no colour image (outputs.frame_files)");
        q.color = d.color;
      }
      q.title = last.index == 0 ? std::to_string(grasps.size()) + " seeds coloured by E"
                                : "final iteration: " + std::to_string(grasps.size()) +
                                      " candidates coloured by E";
      draw_to_size(
          [&](double w, const fs::path& p) {
            q.width_in = w;
            overlays::write_quality_figure(d.depth, grasps, e, k, d.gripper, q, p);
          },
          q.width_in, style, out);
      return;
    }
    case SessionFigure::kCem:
      draw_cem_to_size(style, out, [&](const overlays::CemFigureOptions& c, const fs::path& p) {
        overlays::write_cem_figure(d.depth, *d.cem, k, d.gripper, c, p);
      });
      return;
    case SessionFigure::kHeatmap: {
      if (d.grasp_function == nullptr)
        throw_file_error(out, "the session has no grasp function (grasp_function.enabled)");
      overlays::GraspFunctionFigureOptions h;
      h.colormap = style.colormap;
      h.dpi = style.dpi;
      h.sigma_m = d.kernel_sigma;
      h.include_off_object = d.include_off_object;
      draw_to_size(
          [&](double w, const fs::path& p) {
            h.width_in = w;
            overlays::write_grasp_function_figure(d.depth, *d.grasp_function, k, h, p);
          },
          h.width_in, style, out);
      return;
    }
    case SessionFigure::kSampling: {
      if (d.sample == nullptr || d.sample->edges.empty())
        throw_file_error(out, "the session's seeds were not sampled (sampler.grasps)");
      overlays::SamplingFigureOptions s;
      s.dpi = style.dpi;
      draw_to_size(
          [&](double w, const fs::path& p) {
            s.width_in = w;
            overlays::write_sampling_figure(d.depth, *d.sample, {}, k, d.gripper, s, p);
          },
          s.width_in, style, out);
      return;
    }
    case SessionFigure::kCrops: {
      overlays::CropMontageOptions c;
      c.dpi = style.dpi;
      draw_to_size(
          [&](double w, const fs::path& p) {
            c.cell_in = w;
            write_crops(d, c, p);
          },
          c.cell_in, style, out);
      return;
    }
  }
}

void write_comparison_figure(const SessionFigureData& d, const std::vector<std::string>& names,
                             const std::vector<const sessions::CemResult*>& runs,
                             const FigureStyle& style, const fs::path& out) {
  draw_cem_to_size(style, out, [&](const overlays::CemFigureOptions& c, const fs::path& p) {
    overlays::write_cem_comparison_figure(d.depth, names, runs, d.intrinsics, d.gripper, c, p);
  });
}

}  // namespace graspscope::exporting
