#include "graspscope/overlays/quality_figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "cairo_image.hpp"
#include "chart.hpp"
#include "figure_parts.hpp"
#include "grasp_glyph.hpp"
#include "grasp_labels.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "phrase_lines.hpp"
#include "scale_bar.hpp"
#include "text_block.hpp"

namespace graspscope::overlays {
namespace {

constexpr double kPadPixels = 40;  // image pixels shown around the grasps

// The part of the image the grasps cover, padded, within the image.
cv::Rect grasp_region(const std::vector<sessions::Grasp2D>& grasps,
                      const render::CameraIntrinsics& k, const cv::Size& size) {
  if (grasps.empty()) return {0, 0, size.width, size.height};
  double x0 = size.width, y0 = size.height, x1 = 0, y1 = 0;
  for (const auto& g : grasps)
    for (const Eigen::Vector2d& p : g.endpoints(k)) {
      x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y());
      x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
    }
  const int left = std::clamp(static_cast<int>(x0 - kPadPixels), 0, size.width - 1);
  const int top = std::clamp(static_cast<int>(y0 - kPadPixels), 0, size.height - 1);
  const int right = std::clamp(static_cast<int>(x1 + kPadPixels), left + 1, size.width);
  const int bottom = std::clamp(static_cast<int>(y1 + kPadPixels), top + 1, size.height);
  return {left, top, right - left, bottom - top};
}

// Layout, points.
constexpr double kMargin = 10, kTitleGap = 8, kCaptionGap = 8, kBarGap = 12, kBarWidth = 12;
constexpr double kTitleFont = 11, kCaptionFont = 10, kLabelFont = 7;

struct Fonts {
  double title, caption, label, bar, least;  // bar 0: the colour bar's own
};
Fonts fonts_of(const QualityFigureOptions& o) {
  if (o.font_pt <= 0) return {kTitleFont, kCaptionFont, kLabelFont, 0, 6};
  const double f = o.font_pt;
  return {std::max(f, kTitleFont * f / kCaptionFont), f, f, f, f};
}

std::string title_of(const std::vector<sessions::Grasp2D>& grasps, const QualityFigureOptions& o) {
  return o.title.empty() ? std::to_string(grasps.size()) + " grasps coloured by expected quality"
                         : o.title;
}

std::string caption_of(double depth, double e) {
  return format("best grasp (red): depth %.3f m, E = %.3f", depth, e);
}

constexpr double kSwatch = 10, kSwatchGap = 4, kLegendLine = 1.6;  // line: of the font size

int class_count_of(const QualityFigureOptions& o) {
  if (o.class_count > 0) return o.class_count;
  int most = 1;
  for (int c : o.classes) most = std::max(most, c + 1);
  return most;
}

// The classes' legend lines: "class k: n" (n grasps of class k), class 0 first.
std::vector<std::string> class_lines(const QualityFigureOptions& o) {
  std::vector<std::size_t> counts(static_cast<std::size_t>(class_count_of(o)), 0);
  for (int c : o.classes)
    if (c >= 0 && static_cast<std::size_t>(c) < counts.size())
      ++counts[static_cast<std::size_t>(c)];
  std::vector<std::string> lines;
  for (std::size_t k = 0; k < counts.size(); ++k)
    lines.push_back(format("class %zu: %zu", k, counts[k]));
  return lines;
}

double class_value(int c, int count) {
  return count > 1 ? static_cast<double>(c) / (count - 1) : 0;
}

struct Plan {
  QualityFigureLayout layout;
  Fonts fonts;
  DrawnRange range;
  TextBlock title, caption;
};

// caption: the best grasp's, or empty. The digits of DejaVu Sans are of one width, so any E and
// depth give the caption's size.
Plan plan_of(const cv::Mat& depth, const std::vector<sessions::Grasp2D>& grasps,
             const render::CameraIntrinsics& k, const QualityFigureOptions& o,
             const std::vector<double>& expected, const std::string& caption) {
  Plan plan;
  plan.fonts = fonts_of(o);
  plan.range = drawn_range(o.range, expected);
  QualityFigureLayout& l = plan.layout;
  l.crop = grasp_region(grasps, k, depth.size());
  const double width = o.width_in * kPointsPerInch;
  double room = 0;
  const std::vector<std::string> legend =
      o.color_by_class ? class_lines(o) : std::vector<std::string>{};
  const double legend_font = o.font_pt > 0 ? o.font_pt : 9;
  double legend_w = 0;
  for (const std::string& line : legend)
    legend_w = std::max(legend_w, kSwatch + kSwatchGap + measure_text(line, {legend_font}).width);
  for (int pass = 0; pass < 3; ++pass) {  // the bar's label wraps as the panel gets shorter
    const double bar_h = pass == 0 ? 1e4 : l.colorbar.height;
    const double needed =
        o.color_by_class
            ? legend_w - kBarWidth
            : colorbar_labels_box({0, 0, kBarWidth, bar_h}, plan.range.lo, plan.range.hi,
                                  plan.range.label, plan.fonts.bar, true)
                  .width;
    if (pass > 0 && needed <= room + 1e-9) break;
    room = needed;
    const double panel_w = std::max(kMinQualityPanelIn * kPointsPerInch,
                                    width - 2 * kMargin - kBarGap - kBarWidth - room);
    l.width_pt = 2 * kMargin + panel_w + kBarGap + kBarWidth + room;
    l.scale = panel_w / l.crop.width;
    plan.title = fit_text_block(title_of(grasps, o), TextStyle{plan.fonts.title},
                                l.width_pt - 2 * kMargin, 3, plan.fonts.least);
    const double top = kMargin + plan.title.height() + kTitleGap;
    l.panel = {kMargin, top, panel_w, l.crop.height * l.scale};
    l.colorbar = {kMargin + panel_w + kBarGap, top, kBarWidth, l.panel.height};
    if (o.color_by_class) {
      l.legend = {l.colorbar.x, top, legend_w, legend.size() * kLegendLine * legend_font};
      l.colorbar = {};
    }
    plan.caption = caption.empty() ? TextBlock{TextStyle{}, {}}
                                   : phrase_block(caption, TextStyle{plan.fonts.caption}, panel_w,
                                                  3, plan.fonts.least);
    l.height_pt = std::max(top + l.panel.height, l.legend.y + l.legend.height) +
                  (caption.empty() ? 0 : kCaptionGap + plan.caption.height()) + kMargin;
  }
  return plan;
}

}  // namespace

QualityFigureLayout quality_figure_layout(const cv::Mat& depth,
                                          const std::vector<sessions::Grasp2D>& grasps,
                                          const render::CameraIntrinsics& k,
                                          const QualityFigureOptions& o,
                                          const std::vector<double>& expected) {
  const bool best = o.highlight_best && !grasps.empty();
  return plan_of(depth, grasps, k, o, expected, best ? caption_of(0, 0) : "").layout;
}

void write_quality_figure(const cv::Mat& depth, const std::vector<sessions::Grasp2D>& grasps,
                          const std::vector<double>& expected, const render::CameraIntrinsics& k,
                          const sessions::Gripper& gripper, const QualityFigureOptions& o,
                          const std::filesystem::path& out) {
  if (expected.size() != grasps.size())
    throw_file_error(out, "one expected quality per grasp is needed");
  if (!o.classes.empty() && o.classes.size() != grasps.size())
    throw_file_error(out, "one class per grasp is needed for the class labels");
  if (o.color_by_class && o.classes.size() != grasps.size())
    throw_file_error(out, "one class per grasp is needed to colour the grasps by class");
  if (o.color_by_class)
    for (int c : o.classes)
      if (c < 0 || c >= class_count_of(o))
        throw_file_error(out,
                         format("class %d is not one of the %d classes", c, class_count_of(o)));
  if (!o.ids.empty() && o.ids.size() != grasps.size())
    throw_file_error(out, "one id per grasp is needed for the id labels");
  if (!o.color.empty() && (o.color.type() != CV_8UC3 || o.color.size() != depth.size()))
    throw_file_error(out, "the colour image must be 8-bit BGR of the depth image's size");
  const Colormap map = named_colormap(o.colormap, out);
  std::vector<std::size_t> order(grasps.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return expected[a] < expected[b]; });
  if (o.color_by_class)  // the better classes on top
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return o.classes[a] < o.classes[b]; });
  const bool best = o.highlight_best && !grasps.empty();
  Plan plan;
  try {
    plan = plan_of(depth, grasps, k, o, expected,
                   best ? caption_of(grasps[order.back()].depth, expected[order.back()]) : "");
  } catch (const Error& e) {
    throw_file_error(out, e.what());
  }
  const QualityFigureLayout& l = plan.layout;
  const int classes = class_count_of(o);
  const auto color_of = [&](std::size_t i) {
    return o.color_by_class ? map.at(class_value(o.classes[i], classes))
                            : map.at(plan.range.t(expected[i]));
  };
  const cv::Rect& roi = l.crop;
  const Rect& panel = l.panel;
  const double scale = l.scale;
  Canvas canvas(out, l.width_pt / kPointsPerInch, l.height_pt / kPointsPerInch, o.dpi);
  cairo_t* cr = canvas.cr();

  // The depth (or colour) image, then the grasps in image pixels.
  const auto [lo, hi] = depth_range(depth);
  const Surface background = o.color.empty()
                                 ? depth_surface(depth, lo, hi, Colormap::named("gray_r"))
                                 : color_surface(o.color);
  enter_image_panel(cr, panel.x, panel.y, panel.width, panel.height, scale, roi);
  cairo_set_source_surface(cr, background.get(), 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  // Faded, so that the dark end of the colour map stands out on far depths too.
  cairo_set_source_rgba(cr, 1, 1, 1, kDepthFade);
  cairo_paint(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  std::vector<GlyphStroke> strokes;
  for (std::size_t i : order)
    strokes.push_back({&grasps[i], color_of(i), o.glyph.line_width / scale});
  draw_grasps(cr, strokes, k, gripper, o.glyph);
  if (best) {
    const sessions::Grasp2D& g = grasps[order.back()];
    draw_highlight(
        cr, [&] { draw_grasp(cr, g, k, gripper, o.glyph); }, 2 * o.glyph.line_width / scale);
  }
  cairo_restore(cr);
  draw_frame(canvas, panel);
  canvas.mark(BoxKind::kPanel, panel, "image");
  // Labels in points beside each centre, best first (text does not scale with pixels).
  const bool class_texts = !o.classes.empty() && !o.color_by_class;
  if (class_texts || !o.ids.empty()) {
    std::vector<GraspLabel> labels;
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      const std::size_t i = *it;
      std::string text = o.ids.empty() ? "" : std::to_string(o.ids[i]);
      if (class_texts) text += (text.empty() ? "" : ": ") + std::to_string(o.classes[i]);
      const Eigen::Vector2d& c = grasps[i].center;
      labels.push_back(
          {{panel.x + (c.x() - roi.x) * scale, panel.y + (c.y() - roi.y) * scale}, text});
    }
    draw_grasp_labels(&canvas, panel, labels, TextStyle{plan.fonts.label}, true);
  }
  draw_scale_bar(canvas, panel, depth, roi, scale, k, o.font_pt);
  draw_text_block(canvas, panel.x, kMargin, plan.title);
  if (best) draw_text_block(canvas, panel.x, panel.y + panel.height + kCaptionGap, plan.caption);
  if (!o.color_by_class) {
    draw_colorbar(canvas, l.colorbar, map, plan.range.lo, plan.range.hi, plan.range.label,
                  plan.fonts.bar, true);
  } else {
    canvas.mark(BoxKind::kLegend, l.legend, "classes");
    const double font = o.font_pt > 0 ? o.font_pt : 9, step = kLegendLine * font;
    TextStyle text{font};
    text.v_align = VAlign::kCenter;
    text.within = true;
    const std::vector<std::string> lines = class_lines(o);
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const double y = l.legend.y + (k + 0.5) * step;
      canvas.fill_rect({l.legend.x, y - kSwatch / 2, kSwatch, kSwatch},
                       map.at(class_value(static_cast<int>(k), classes)));
      canvas.draw_text(l.legend.x + kSwatch + kSwatchGap, y, lines[k], text);
    }
  }
  canvas.save();
}

}  // namespace graspscope::overlays
