#include "graspscope/overlays/cem_figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "cairo_image.hpp"
#include "chart.hpp"
#include "figure_parts.hpp"
#include "grasp_glyph.hpp"
#include "grasp_labels.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "phrase_lines.hpp"
#include "scale_bar.hpp"
#include "text_block.hpp"

namespace graspscope::overlays {
namespace {

using sessions::CemCandidate;
using sessions::CemIteration;
using sessions::CemResult;

constexpr double kPadPixels = 20;   // image pixels shown around the candidates
constexpr double kMinAspect = 0.6;  // the crop's short side at least this share of its long side
constexpr int kMaxColumns = 4;      // snapshot panels in a row of the grid
constexpr Rgb kOutlierColor{228, 26, 28};
constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kEliteOutline{0, 0, 0};     // shows on the near (white) objects and the grey table
constexpr Rgb kChipColor{175, 175, 175};  // legend samples on about the faded table's grey

// Lines, points (divided by the scale inside an image panel).
constexpr double kCandidateLine = 1.0;
constexpr double kEliteLine = 1.5;
constexpr double kHalo = 0.55;  // the elites' and the crosses' outlines, each side of the line
constexpr double kBestLine = 3.0;
constexpr double kCrossArm = 3.2;
constexpr double kCrossLine = 1.4;

// Layout, points.
constexpr double kMargin = 10;
constexpr double kRowLabelBand = 16;  // the comparison's row names, left of the panels
constexpr double kGap = 8;            // between panels of a row
constexpr double kTitleGap = 4;       // under the figure's title and a panel's
constexpr double kCaptionGap = 4;     // between a panel and its caption
constexpr double kRowGap = 8;         // under a row of panels and their captions
constexpr double kBarGap = 12, kBarWidth = 12, kBarRoom = 48;  // colour bar, ticks and label
constexpr double kLegendLine = 16;
constexpr double kChipWidth = 20, kChipHeight = 11, kLegendSpacing = 14;
constexpr double kTitleFont = 11, kPanelFont = 9, kSmallFont = 9, kNameFont = 10;

std::string panel_letter(std::size_t i) {
  std::string letter;
  for (std::size_t n = i + 1; n > 0; n = (n - 1) / 26)
    letter.insert(letter.begin(), static_cast<char>('A' + (n - 1) % 26));
  return letter;
}

// The image region glyphs cover (jaw bars included), in pixel coordinates.
struct Extent {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
  double x1 = -x0, y1 = -x0;
  bool empty() const { return !(x0 <= x1 && y0 <= y1); }
  void add(const Eigen::Vector2d& p) {
    if (!p.allFinite()) return;
    x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
  }
  void add(const sessions::Grasp2D& g, const render::CameraIntrinsics& k,
           const sessions::Gripper& gripper) {
    sessions::Grasp2D jaw = g;
    jaw.width = gripper.jaw_length;
    const double half_bar = jaw.width_px(k) / 2;
    for (const Eigen::Vector2d& p : g.endpoints(k)) {
      add(p - Eigen::Vector2d(half_bar, half_bar));
      add(p + Eigen::Vector2d(half_bar, half_bar));
    }
  }
};

// The padded extent, widened to a readable aspect and kept within the image; pixel (x, y) covers
// [x - 0.5, x + 0.5].
cv::Rect crop_of(const Extent& e, const cv::Size& size) {
  if (e.empty()) return {0, 0, size.width, size.height};
  double x0 = e.x0 - kPadPixels + 0.5, x1 = e.x1 + kPadPixels + 0.5;
  double y0 = e.y0 - kPadPixels + 0.5, y1 = e.y1 + kPadPixels + 0.5;
  const double w = x1 - x0, h = y1 - y0;
  if (h < kMinAspect * w) y0 -= (kMinAspect * w - h) / 2, y1 += (kMinAspect * w - h) / 2;
  if (w < kMinAspect * h) x0 -= (kMinAspect * h - w) / 2, x1 += (kMinAspect * h - w) / 2;
  fit_into(x0, x1, size.width);
  fit_into(y0, y1, size.height);
  const int left = std::clamp(static_cast<int>(std::floor(x0)), 0, size.width - 1);
  const int top = std::clamp(static_cast<int>(std::floor(y0)), 0, size.height - 1);
  const int right = std::clamp(static_cast<int>(std::ceil(x1)), left + 1, size.width);
  const int bottom = std::clamp(static_cast<int>(std::ceil(y1)), top + 1, size.height);
  return {left, top, right - left, bottom - top};
}

enum class Marker { kCandidate, kElite, kOutlier, kBest, kNoReturn, kText };
struct LegendItem {
  Marker marker;
  std::string text;
  double width = 0;  // chip, gap and text, points
};

// The figure's text sizes, points.
struct Fonts {
  double title, panel, small, name;
  double bar;    // 0: the colour bar's own
  double least;  // no text shrinks below this to fit
};

Fonts fonts_of(const CemFigureOptions& o) {
  if (o.font_pt <= 0) return {kTitleFont, kPanelFont, kSmallFont, kNameFont, 0, 6};
  const double f = o.font_pt, k = f / kSmallFont;
  return {kTitleFont * k, f, f, kNameFont * k, f, f};
}

// What a panel says: "(letter) title" above it, caption under it; no letter: an empty cell.
struct PanelText {
  std::string letter, title, caption;
  std::string short_title = {};  // where title takes more than two lines
};

struct PlannedPanel {
  TextBlock head, title, caption;  // head: "(A) " in bold; the title right of it
};

struct RunName {
  std::string text;
  TextStyle style;
  double x = 0, y = 0;
};

struct Plan {
  CemFigureLayout layout;
  Fonts fonts;
  DrawnRange range;
  TextBlock title;
  std::vector<PlannedPanel> texts;  // one per panel
  std::vector<RunName> names;
  std::vector<LegendItem> legend;
  std::vector<std::vector<std::size_t>> legend_lines;  // indices into legend
  double legend_line = kLegendLine;
};

TextBlock no_text() { return {TextStyle{}, {""}}; }

// Lays out runs of texts.size() / runs panels (a row of the page holds at most max_columns;
// names: the runs' names left of their rows, or none) showing the crop, the legend wrapped to
// the width. bar_room: the colour bar's ticks and label right of it.
Plan plan_with(const cv::Mat& depth, const Extent& extent, const std::vector<PanelText>& texts,
               const std::vector<std::string>& names, std::size_t runs, int max_columns,
               const std::string& title, std::vector<LegendItem> legend, const DrawnRange& range,
               const CemFigureOptions& o, double bar_room, bool one_row) {
  Plan plan;
  plan.fonts = fonts_of(o);
  plan.range = range;
  const Fonts& f = plan.fonts;
  CemFigureLayout& l = plan.layout;
  l.crop = crop_of(extent, depth.size());
  l.run_panels = texts.size() / runs;
  TextStyle name_style{f.name};
  name_style.bold = true;
  const double left =
      kMargin + (names.empty() ? 0 : measure_text(names.front(), name_style).height() + 4);
  const double fixed = left + kBarGap + kBarWidth + bar_room + kMargin;
  const int most = std::max(1, std::min(static_cast<int>(l.run_panels), max_columns));
  double panel_w = o.panel_width_in * kPointsPerInch;
  l.columns = most;
  if (o.width_in > 0 && one_row) {
    panel_w = (o.width_in * kPointsPerInch - fixed - (l.columns - 1) * kGap) / l.columns;
    panel_w = std::max(panel_w, 1.0);
  } else if (o.width_in > 0) {
    const double min_w = kMinCemPanelIn * kPointsPerInch;
    for (l.columns = most; l.columns > 1; --l.columns)
      if ((o.width_in * kPointsPerInch - fixed - (l.columns - 1) * kGap) / l.columns >= min_w)
        break;
    panel_w =
        std::max(min_w, (o.width_in * kPointsPerInch - fixed - (l.columns - 1) * kGap) / l.columns);
  }
  l.scale = panel_w / l.crop.width;
  const double panel_h = l.crop.height * l.scale;
  l.width_pt = fixed + l.columns * panel_w + (l.columns - 1) * kGap;

  // The legend's items, each its chip and text; the page at least as wide as the widest.
  plan.legend = std::move(legend);
  double widest = 0;
  for (LegendItem& item : plan.legend) {
    item.width = (item.marker == Marker::kText ? 0 : kChipWidth + 4) +
                 measure_text(item.text, TextStyle{f.small}).width;
    widest = std::max(widest, item.width);
  }
  l.width_pt = std::max(l.width_pt, left + widest + kMargin);
  const double text_w = l.width_pt - left - kMargin;
  for (std::size_t i = 0; i < plan.legend.size(); ++i) {
    double used = -kLegendSpacing;
    if (!plan.legend_lines.empty())
      for (std::size_t j : plan.legend_lines.back()) used += plan.legend[j].width + kLegendSpacing;
    if (plan.legend_lines.empty() || used + kLegendSpacing + plan.legend[i].width > text_w)
      plan.legend_lines.emplace_back();
    plan.legend_lines.back().push_back(i);
  }
  plan.legend_line = std::max(kLegendLine, 1.75 * f.small);

  plan.title = fit_text_block(title, TextStyle{f.title}, text_w, 3, f.least);
  for (const PanelText& t : texts) {
    PlannedPanel p{no_text(), no_text(), no_text()};
    if (!t.letter.empty()) {
      TextStyle bold{f.panel};
      bold.bold = true;
      const std::string head = "(" + t.letter + ") ";
      const double head_w = measure_text(head, bold).width;
      p.title = phrase_block(t.title, TextStyle{f.panel}, panel_w - head_w, 3, f.least);
      if (p.title.lines.size() > 2 && !t.short_title.empty())
        p.title = phrase_block(t.short_title, TextStyle{f.panel}, panel_w - head_w, 3, f.least);
      bold.size_pt = p.title.style.size_pt;
      p.head = {bold, {head}};
    }
    if (!t.caption.empty())
      p.caption = phrase_block(t.caption, TextStyle{f.small}, panel_w, 3, f.least);
    plan.texts.push_back(std::move(p));
  }

  // Rows of the page, top down: the panels' titles, the panels, their captions.
  const std::size_t run_rows = (l.run_panels + l.columns - 1) / l.columns;
  double y = kMargin + plan.title.height() + kTitleGap;
  l.panels.resize(texts.size());
  for (std::size_t run = 0; run < runs; ++run) {
    for (std::size_t row = 0; row < run_rows; ++row) {
      const std::size_t first = run * l.run_panels + row * l.columns;
      const std::size_t last = std::min(first + l.columns, (run + 1) * l.run_panels);
      double title_h = 0, caption_h = 0;
      for (std::size_t i = first; i < last; ++i) {
        if (!texts[i].letter.empty()) title_h = std::max(title_h, plan.texts[i].title.height());
        if (!texts[i].caption.empty())
          caption_h = std::max(caption_h, plan.texts[i].caption.height() + kCaptionGap);
      }
      y += title_h + kTitleGap;
      for (std::size_t i = first; i < last; ++i)
        l.panels[i] = {left + (i - first) * (panel_w + kGap), y, panel_w, panel_h};
      y += panel_h + caption_h + kRowGap;
    }
    if (!names.empty()) {
      const Rect& first = l.panels[run * l.run_panels];
      const double span = y - kRowGap - first.y;
      TextStyle style = name_style;
      style.h_align = HAlign::kCenter;
      style.v_align = VAlign::kBottom;
      style.angle_deg = 90;
      const TextBlock fit = fit_text_block(names[run], style, span, 1, f.least);
      style.size_pt = fit.style.size_pt;
      plan.names.push_back({fit.lines.front(), style, first.x - 4, first.y + span / 2});
    }
  }
  double right = 0, bottom = 0;
  for (const Rect& p : l.panels) right = std::max(right, p.x + p.width);
  for (const Rect& p : l.panels) bottom = std::max(bottom, p.y + p.height);
  l.colorbar = {right + kBarGap, l.panels.front().y, kBarWidth, bottom - l.panels.front().y};
  double legend_w = 0;
  for (const auto& line : plan.legend_lines) {
    double w = -kLegendSpacing;
    for (std::size_t i : line) w += plan.legend[i].width + kLegendSpacing;
    legend_w = std::max(legend_w, w);
  }
  const double legend_top = y - kRowGap + 4;
  l.legend = {left, legend_top, legend_w, plan.legend_lines.size() * plan.legend_line};
  l.height_pt = legend_top + l.legend.height + kMargin - 4;
  return plan;
}

// plan_with, with as much room right of the colour bar as its ticks and label take.
Plan plan_grid(const cv::Mat& depth, const Extent& extent, const std::vector<PanelText>& texts,
               const std::vector<std::string>& names, std::size_t runs, int max_columns,
               const std::string& title, const std::vector<LegendItem>& legend,
               const DrawnRange& range, const CemFigureOptions& o) {
  const Fonts f = fonts_of(o);
  double room =
      colorbar_labels_box({0, 0, kBarWidth, 1e4}, range.lo, range.hi, range.label, f.bar, true)
          .width;
  Plan plan;
  bool one_row = false;
  for (int pass = 0; pass < 4; ++pass) {
    plan = plan_with(depth, extent, texts, names, runs, max_columns, title, legend, range, o, room,
                     one_row);
    // Held by a height, the wrapped rows are too tall: a row per run of smaller panels.
    if (!one_row && o.height_in > 0 && plan.layout.height_pt > o.height_in * kPointsPerInch &&
        plan.layout.columns < std::min(static_cast<int>(plan.layout.run_panels), max_columns)) {
      one_row = true;
      continue;
    }
    const double needed =
        colorbar_labels_box(plan.layout.colorbar, range.lo, range.hi, range.label, f.bar, true)
            .width;
    if (needed <= room + 1e-9) break;
    room = needed;
  }
  return plan;
}

Extent extent_of(const std::vector<const CemResult*>& runs, const render::CameraIntrinsics& k,
                 const sessions::Gripper& gripper) {
  Extent e;
  for (const CemResult* run : runs)
    if (run)
      for (const CemIteration& it : run->iterations)
        for (const CemCandidate& c : it.candidates) e.add(c.grasp, k, gripper);
  return e;
}

std::string grid_title(const CemResult& cem) {
  const std::size_t n = cem.iterations.size();
  if (n <= 1) return "CEM seeds coloured by expected quality";
  return format("CEM: the seeds and %zu iteration%s, coloured by expected quality", n - 1,
                n == 2 ? "" : "s");
}

std::string comparison_title(const std::vector<std::string>& names) {
  std::string title;
  for (std::size_t i = 0; i < names.size(); ++i) title.append(i ? " vs " : "").append(names[i]);
  return title.append(" through the CEM, coloured by expected quality");
}

std::string iteration_text(const CemIteration& it, bool long_form) {
  std::string text = it.index == 0 ? "seeds: " : "iteration " + std::to_string(it.index) + ": ";
  if (it.candidates.empty()) return text.append("no candidates");
  double best = -std::numeric_limits<double>::infinity();
  for (const CemCandidate& c : it.candidates) best = std::max(best, c.quality.expected);
  text.append(std::to_string(it.candidates.size()));
  if (long_form) text.append(it.candidates.size() == 1 ? " candidate" : " candidates");
  return text.append(format(", best E %.2f", best));
}

std::string best_caption(const char* what, const CemCandidate& best) {
  return format("%s (red): depth %.3f m, E = %.3f", what, best.grasp.depth, best.quality.expected);
}

int comparison_columns(const std::vector<const CemResult*>& runs) {
  std::size_t n = 0;
  for (const CemResult* run : runs)
    if (run) n = std::max(n, run->iterations.size());
  return static_cast<int>(n) + 1;
}

// What a CEM figure draws, whichever kind: each panel's texts and the candidates whose ids it
// may show (null runs: a layout without texts, for the layout functions).
struct Figure {
  std::vector<PanelText> texts;
  std::vector<std::vector<const CemCandidate*>> shown;  // one per panel
  std::vector<std::string> names;                       // the comparison's runs
  std::size_t runs = 1;
  int max_columns = kMaxColumns;
  std::string title;
  const char* best_text = "best grasp";
  std::vector<double> expected;  // every E drawn
};

std::vector<const CemCandidate*> all_of(const CemIteration& it) {
  std::vector<const CemCandidate*> all;
  for (const CemCandidate& c : it.candidates) all.push_back(&c);
  return all;
}

Figure grid_figure(const CemResult& cem, const CemFigureOptions& o) {
  Figure f;
  f.title = o.title.empty() ? grid_title(cem) : o.title;
  const std::size_t n = std::max<std::size_t>(1, cem.iterations.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (i >= cem.iterations.size()) {
      f.texts.push_back({panel_letter(i), "", ""});
      f.shown.emplace_back();
      continue;
    }
    const CemIteration& it = cem.iterations[i];
    f.texts.push_back({panel_letter(i), iteration_text(it, i == 0),
                       i + 1 == n ? best_caption("best grasp", cem.best()) : "",
                       iteration_text(it, false)});
    f.shown.push_back(all_of(it));
    for (const CemCandidate& c : it.candidates) f.expected.push_back(c.quality.expected);
  }
  return f;
}

Figure comparison_figure(const std::vector<std::string>& names,
                         const std::vector<const CemResult*>& runs, const CemFigureOptions& o) {
  Figure f;
  f.title = o.title.empty() ? comparison_title(names) : o.title;
  f.names = names;
  f.runs = std::max<std::size_t>(1, runs.size());
  f.best_text = "final grasp";
  const int columns = comparison_columns(runs);
  f.max_columns = columns;
  std::size_t letter = 0;
  for (std::size_t r = 0; r < f.runs; ++r) {
    const CemResult* run = r < runs.size() ? runs[r] : nullptr;
    for (int c = 0; c < columns; ++c) {
      const std::size_t i = static_cast<std::size_t>(c);
      if (run == nullptr || run->iterations.empty()) {
        f.texts.push_back({panel_letter(letter++), "", ""});
        f.shown.emplace_back();
      } else if (c + 1 == columns) {
        const int best_index = run->iterations[run->best_iteration].index;
        f.texts.push_back({panel_letter(letter++),
                           run->best_iteration == 0
                               ? std::string("final grasp (seeds)")
                               : format("final grasp (iteration %d)", best_index),
                           best_caption("final", run->best())});
        f.shown.push_back({&run->best()});
      } else if (i < run->iterations.size()) {
        const CemIteration& it = run->iterations[i];
        f.texts.push_back(
            {panel_letter(letter++), iteration_text(it, i == 0), "", iteration_text(it, false)});
        f.shown.push_back(all_of(it));
        for (const CemCandidate& cand : it.candidates) f.expected.push_back(cand.quality.expected);
      } else {
        f.texts.emplace_back();  // an empty cell
        f.shown.emplace_back();
      }
    }
  }
  return f;
}

// The ids of a panel's candidates, best first, at their centres.
std::vector<GraspLabel> id_labels(const CemFigureLayout& l, std::size_t panel,
                                  std::vector<const CemCandidate*> shown) {
  std::stable_sort(shown.begin(), shown.end(), [](const CemCandidate* a, const CemCandidate* b) {
    return sessions::ranks_above(*a, *b);
  });
  std::vector<GraspLabel> labels;
  for (const CemCandidate* c : shown)
    labels.push_back({l.to_canvas(panel, c->grasp.center), std::to_string(c->id)});
  return labels;
}

std::vector<LegendItem> legend_items(const cv::Mat& depth, const cv::Rect& crop, const Figure& f,
                                     const std::string& ids_note) {
  std::vector<LegendItem> legend{{Marker::kCandidate, "candidate"},
                                 {Marker::kElite, "elite (refits the mixture)"},
                                 {Marker::kOutlier, "outlier (dropped by the guard)"},
                                 {Marker::kBest, f.best_text}};
  if (has_no_return(depth, crop)) legend.push_back({Marker::kNoReturn, "no return"});
  if (!ids_note.empty()) legend.push_back({Marker::kText, ids_note});
  return legend;
}

Plan plan_figure(const cv::Mat& depth, const Extent& extent, const Figure& f,
                 const CemFigureOptions& o) {
  const DrawnRange range = drawn_range(o.range, f.expected);
  const cv::Rect crop = crop_of(extent, depth.size());
  Plan plan = plan_grid(depth, extent, f.texts, f.names, f.runs, f.max_columns, f.title,
                        legend_items(depth, crop, f, ""), range, o);
  if (!o.ids) return plan;
  // Where the ids find places: the legend says how many did.
  std::size_t placed = 0, total = 0;
  for (std::size_t i = 0; i < f.shown.size(); ++i) {
    const auto labels = id_labels(plan.layout, i, f.shown[i]);
    total += labels.size();
    placed += draw_grasp_labels(nullptr, plan.layout.panels[i], labels, TextStyle{plan.fonts.small},
                                false);
  }
  const std::string note =
      placed == total
          ? std::string("numbers: the candidates' ids")
          : format("numbers: candidate ids, %zu of %zu (the others had no room)", placed, total);
  return plan_grid(depth, extent, f.texts, f.names, f.runs, f.max_columns, f.title,
                   legend_items(depth, crop, f, note), range, o);
}

// What both figures check first; Error naming out.
void check_input(const cv::Mat& depth, const CemFigureOptions& o,
                 const std::filesystem::path& out) {
  if (depth.empty() || depth.type() != CV_32FC1)
    throw_file_error(out, "the depth image must be a non-empty H x W float32 image of metres");
  if (!(o.panel_width_in > 0 && std::isfinite(o.panel_width_in)))
    throw_file_error(out, format("panel_width_in must be a positive number of inches, got %g",
                                 o.panel_width_in));
  if (!(o.width_in >= 0 && std::isfinite(o.width_in)))
    throw_file_error(
        out, format("width_in must be 0 or a positive number of inches, got %g", o.width_in));
  try {
    drawn_range(o.range, {});
  } catch (const Error& e) {
    throw_file_error(out, e.what());
  }
}

// which: how messages name the run ("the CEM result ", "CEM run \"NAME\" ").
void check_run(const CemResult& cem, const std::filesystem::path& out, const std::string& which) {
  if (cem.iterations.empty()) throw_file_error(out, which + "has no iterations to draw");
  for (std::size_t i = 0; i < cem.iterations.size(); ++i)
    for (std::size_t j = 0; j < cem.iterations[i].candidates.size(); ++j) {
      const sessions::Grasp2D& g = cem.iterations[i].candidates[j].grasp;
      if (!(g.center.allFinite() && std::isfinite(g.angle) && g.depth > 0 &&
            std::isfinite(g.depth) && g.width > 0 && std::isfinite(g.width)))
        throw_file_error(
            out,
            format("%siteration %zu, candidate %zu: its grasp cannot be drawn (centre (%g, "
                   "%g) px, angle %g rad, depth %g m, width %g m; expected a finite centre "
                   "and angle and a positive depth and width)",
                   which.c_str(), i, j, g.center.x(), g.center.y(), g.angle, g.depth, g.width));
    }
  if (cem.best_iteration >= cem.iterations.size() ||
      cem.best_index >= cem.iterations[cem.best_iteration].candidates.size())
    throw_file_error(out, format("%sits best grasp (iteration %zu, candidate %zu) does not exist",
                                 which.c_str(), cem.best_iteration, cem.best_index));
}

// Enters the panel in image pixel coordinates (pixel centres at integers) over the faded depth;
// cairo_restore leaves it.
void enter_depth_panel(cairo_t* cr, const CemFigureLayout& l, const Rect& p,
                       const FadedDepth& background) {
  enter_image_panel(cr, p.x, p.y, p.width, p.height, l.scale, l.crop);
  cairo_translate(cr, 0.5, 0.5);
  paint_faded_depth(cr, background);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  // Hundreds of glyphs: cairo's 4 x 4 supersampled coverage looks the same on lines of 1-3 pt as
  // its default (a 256 x 15 grid) and rasterises them in about 60% of the time (PNG only).
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_FAST);
}

// An x of arm half-width arm around (x, y), in the current units.
void draw_cross(cairo_t* cr, double x, double y, double arm) {
  cairo_move_to(cr, x - arm, y - arm);
  cairo_line_to(cr, x + arm, y + arm);
  cairo_move_to(cr, x - arm, y + arm);
  cairo_line_to(cr, x + arm, y - arm);
  cairo_stroke(cr);
}

void draw_outlier(cairo_t* cr, double x, double y, double unit) {
  cairo_set_line_width(cr, (kCrossLine + 2 * kHalo) * unit);
  set_source(cr, kWhite);
  draw_cross(cr, x, y, kCrossArm * unit);
  cairo_set_line_width(cr, kCrossLine * unit);
  set_source(cr, kOutlierColor);
  draw_cross(cr, x, y, kCrossArm * unit);
}

void draw_best(cairo_t* cr, const sessions::Grasp2D& g, const render::CameraIntrinsics& k,
               const sessions::Gripper& gripper, double scale) {
  draw_highlight(
      cr, [&] { draw_grasp(cr, g, k, gripper); }, kBestLine / scale);
}

// The candidates of one iteration in ascending E, elites outlined, outliers crossed. Elites next
// to each other in that order with one colour are outlined together, then drawn: where they
// overlap they merge into one outlined shape.
void draw_candidates(cairo_t* cr, const CemIteration& it, const Colormap& map,
                     const DrawnRange& range, const render::CameraIntrinsics& k,
                     const sessions::Gripper& gripper, double scale) {
  const std::vector<CemCandidate>& cs = it.candidates;
  std::vector<std::size_t> order(cs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return cs[a].quality.expected < cs[b].quality.expected;
  });
  const auto color_of = [&](std::size_t i) {
    return map.at(range.t(cs[order[i]].quality.expected));
  };
  std::vector<GlyphStroke> strokes;
  for (std::size_t begin = 0, end = 0; begin < order.size(); begin = end) {
    const Rgb color = color_of(begin);
    if (!cs[order[begin]].elite) {
      strokes.push_back({&cs[order[begin]].grasp, color, kCandidateLine / scale});
      end = begin + 1;
      continue;
    }
    for (end = begin; end < order.size() && cs[order[end]].elite && color_of(end) == color; ++end)
      strokes.push_back({&cs[order[end]].grasp, kEliteOutline, (kEliteLine + 2 * kHalo) / scale});
    for (std::size_t i = begin; i < end; ++i)
      strokes.push_back({&cs[order[i]].grasp, color, kEliteLine / scale});
  }
  draw_grasps(cr, strokes, k, gripper);
  for (const CemCandidate& c : cs)
    if (c.outlier) draw_outlier(cr, c.grasp.center.x(), c.grasp.center.y(), 1 / scale);
}

void draw_legend(Canvas& canvas, const Plan& plan, const Colormap& map) {
  cairo_t* cr = canvas.cr();
  canvas.mark(BoxKind::kLegend, plan.layout.legend, "legend");
  TextStyle text{plan.fonts.small};
  text.v_align = VAlign::kCenter;
  text.within = true;
  for (std::size_t line = 0; line < plan.legend_lines.size(); ++line) {
    const double y = plan.layout.legend.y + (line + 0.5) * plan.legend_line;
    double x = plan.layout.legend.x;
    for (std::size_t i : plan.legend_lines[line]) {
      const LegendItem& item = plan.legend[i];
      if (item.marker == Marker::kText) {
        canvas.draw_text(x, y, item.text, text);
        x += item.width + kLegendSpacing;
        continue;
      }
      const Rect chip{x, y - kChipHeight / 2, kChipWidth, kChipHeight};
      canvas.fill_rect(chip, item.marker == Marker::kNoReturn ? faded(kNoReturnColor) : kChipColor);
      const double cx = x + kChipWidth / 2;
      cairo_save(cr);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
      switch (item.marker) {
        case Marker::kCandidate:
          cairo_set_line_width(cr, kCandidateLine);
          set_source(cr, map.at(0.5));
          draw_legend_glyph(cr, cx, y);
          break;
        case Marker::kElite:
          cairo_set_line_width(cr, kEliteLine + 2 * kHalo);
          set_source(cr, kEliteOutline);
          draw_legend_glyph(cr, cx, y);
          cairo_set_line_width(cr, kEliteLine);
          set_source(cr, map.at(0.8));
          draw_legend_glyph(cr, cx, y);
          break;
        case Marker::kOutlier:
          draw_outlier(cr, cx, y, 1);
          break;
        case Marker::kBest:
          draw_highlight(
              cr, [&] { draw_legend_glyph(cr, cx, y); }, kBestLine);
          break;
        case Marker::kNoReturn:
        case Marker::kText:
          break;
      }
      cairo_restore(cr);
      canvas.draw_text(x + kChipWidth + 4, y, item.text, text);
      x += item.width + kLegendSpacing;
    }
  }
}

// A panel's frame, its mark on the page, its title above it and its caption under it.
void draw_panel_texts(Canvas& canvas, const Rect& p, const PanelText& what, const PlannedPanel& t) {
  if (what.letter.empty()) return;
  draw_frame(canvas, p);
  canvas.mark(BoxKind::kPanel, p, "panel " + what.letter);
  const double top = p.y - kTitleGap - t.title.height();
  draw_text_block(canvas, p.x, top, t.head);
  draw_text_block(canvas, p.x + t.head.width(), top, t.title);
  if (!what.caption.empty()) draw_text_block(canvas, p.x, p.y + p.height + kCaptionGap, t.caption);
}

// Everything but the image panels' contents: frames, texts, ids, scale bar, colour bar, legend.
void draw_figure_parts(Canvas& canvas, const Plan& plan, const Figure& f, const Colormap& map,
                       std::size_t scale_panel, const cv::Mat& depth,
                       const render::CameraIntrinsics& k, const CemFigureOptions& o) {
  const CemFigureLayout& l = plan.layout;
  for (std::size_t i = 0; i < l.panels.size(); ++i) {
    draw_panel_texts(canvas, l.panels[i], f.texts[i], plan.texts[i]);
    if (o.ids)
      draw_grasp_labels(&canvas, l.panels[i], id_labels(l, i, f.shown[i]),
                        TextStyle{plan.fonts.small}, false);
  }
  draw_scale_bar(canvas, l.panels[scale_panel], depth, l.crop, l.scale, k, o.font_pt);
  for (const RunName& name : plan.names) canvas.draw_text(name.x, name.y, name.text, name.style);
  draw_text_block(canvas, l.panels.front().x, kMargin, plan.title);
  draw_colorbar(canvas, l.colorbar, map, plan.range.lo, plan.range.hi, plan.range.label,
                plan.fonts.bar, true);
  draw_legend(canvas, plan, map);
}

}  // namespace

Eigen::Vector2d CemFigureLayout::to_canvas(std::size_t panel, const Eigen::Vector2d& pixel) const {
  return panel_point(panels.at(panel), crop, scale, pixel);
}

CemFigureLayout cem_figure_layout(const cv::Mat& depth, const sessions::CemResult& cem,
                                  const render::CameraIntrinsics& k,
                                  const sessions::Gripper& gripper, const CemFigureOptions& o) {
  return plan_figure(depth, extent_of({&cem}, k, gripper), grid_figure(cem, o), o).layout;
}

CemFigureLayout cem_comparison_layout(const cv::Mat& depth,
                                      const std::vector<const sessions::CemResult*>& runs,
                                      const render::CameraIntrinsics& k,
                                      const sessions::Gripper& gripper, const CemFigureOptions& o,
                                      const std::vector<std::string>& given) {
  std::vector<std::string> names = given;
  if (names.empty())
    for (std::size_t i = 0; i < runs.size(); ++i) names.push_back("run " + std::to_string(i + 1));
  return plan_figure(depth, extent_of(runs, k, gripper), comparison_figure(names, runs, o), o)
      .layout;
}

void write_cem_figure(const cv::Mat& depth, const sessions::CemResult& cem,
                      const render::CameraIntrinsics& k, const sessions::Gripper& gripper,
                      const CemFigureOptions& o, const std::filesystem::path& out) {
  check_input(depth, o, out);
  check_run(cem, out, "the CEM result ");
  const Colormap map = named_colormap(o.colormap, out);
  const Figure f = grid_figure(cem, o);
  const Plan plan = plan_figure(depth, extent_of({&cem}, k, gripper), f, o);
  const CemFigureLayout& l = plan.layout;
  Canvas canvas(out, l.width_pt / kPointsPerInch, l.height_pt / kPointsPerInch, o.dpi);
  cairo_t* cr = canvas.cr();
  const FadedDepth background = faded_depth(depth, l.crop);

  const std::size_t last = cem.iterations.size() - 1;
  for (std::size_t i = 0; i <= last; ++i) {
    enter_depth_panel(cr, l, l.panels[i], background);
    draw_candidates(cr, cem.iterations[i], map, plan.range, k, gripper, l.scale);
    if (i == last) draw_best(cr, cem.best().grasp, k, gripper, l.scale);
    cairo_restore(cr);
  }
  // One scale bar for all the panels, which share the crop and the scale: in the last.
  draw_figure_parts(canvas, plan, f, map, last, depth, k, o);
  canvas.save();
}

void write_cem_comparison_figure(const cv::Mat& depth, const std::vector<std::string>& names,
                                 const std::vector<const sessions::CemResult*>& runs,
                                 const render::CameraIntrinsics& k,
                                 const sessions::Gripper& gripper, const CemFigureOptions& o,
                                 const std::filesystem::path& out) {
  check_input(depth, o, out);
  if (runs.empty()) throw_file_error(out, "no CEM runs to compare");
  if (names.size() != runs.size())
    throw_file_error(out, format("one name per CEM run is needed: %zu names for %zu runs",
                                 names.size(), runs.size()));
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::string which = "CEM run \"" + names[r] + "\" ";
    if (!runs[r]) throw_file_error(out, which + "is missing (null)");
    check_run(*runs[r], out, which);
  }
  const Colormap map = named_colormap(o.colormap, out);
  const Figure f = comparison_figure(names, runs, o);
  const Plan plan = plan_figure(depth, extent_of(runs, k, gripper), f, o);
  const CemFigureLayout& l = plan.layout;
  Canvas canvas(out, l.width_pt / kPointsPerInch, l.height_pt / kPointsPerInch, o.dpi);
  cairo_t* cr = canvas.cr();
  const FadedDepth background = faded_depth(depth, l.crop);

  for (std::size_t r = 0; r < runs.size(); ++r) {
    const CemResult& run = *runs[r];
    const auto panel = [&](std::size_t c) -> const Rect& { return l.panels[r * l.run_panels + c]; };
    for (std::size_t i = 0; i < run.iterations.size(); ++i) {
      enter_depth_panel(cr, l, panel(i), background);
      draw_candidates(cr, run.iterations[i], map, plan.range, k, gripper, l.scale);
      cairo_restore(cr);
    }
    enter_depth_panel(cr, l, panel(l.run_panels - 1), background);
    draw_best(cr, run.best().grasp, k, gripper, l.scale);
    cairo_restore(cr);
  }
  draw_figure_parts(canvas, plan, f, map, l.panels.size() - 1, depth, k, o);
  canvas.save();
}

}  // namespace graspscope::overlays
