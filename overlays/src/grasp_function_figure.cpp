#include "graspscope/overlays/grasp_function_figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "cairo_image.hpp"
#include "chart.hpp"
#include "figure_parts.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "scale_bar.hpp"

namespace graspscope::overlays {
namespace {

constexpr Rgb kPeakColor{228, 26, 28};
constexpr Rgb kBestColor{255, 255, 255};
constexpr Rgb kChipColor{175, 175, 175};
constexpr Rgb kOutlineColor{255, 255, 255};

// Markers, points.
constexpr double kCrossArm = 3.0, kCircleRadius = 6.0, kDiamondRadius = 4.5, kMarkerLine = 1.6,
                 kHalo = 1.0;

// Layout, points.
constexpr double kMargin = 10, kGap = 10, kRowGap = 6, kCaptionGap = 4, kTitleGap = 4;
constexpr double kBarGap = 12, kBarWidth = 12, kMinPanel = 72;
constexpr double kLegendSpacing = 14, kLineSpacing = 1.25;
// The figure's own sizes; at a paper's font_pt all scaled so that kSmallFont is font_pt.
constexpr double kTitleFont = 11, kPanelFont = 10, kSmallFont = 9;
constexpr double kMinOwnTitle = 6;  // the panel titles shrink to it at the figure's own sizes

// The cells that hold a value in either grid and half a cell around them, within the image; pixel
// (x, y) covers [x - 0.5, x + 0.5].
cv::Rect crop_of(const sessions::GraspFunction& f, const cv::Size& size) {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (int r = 0; r < f.raw.rows; ++r)
    for (int c = 0; c < f.raw.cols; ++c) {
      if (!std::isfinite(f.raw.at<double>(r, c)) && !std::isfinite(f.smoothed.at<double>(r, c)))
        continue;
      const Eigen::Vector2d p = f.cell_center(r, c);
      x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y());
      x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
    }
  if (!(x0 <= x1 && y0 <= y1)) return {0, 0, size.width, size.height};
  const double pad = std::max(f.step, 1);  // the cells' half width and as much again
  const int left = std::clamp(static_cast<int>(std::floor(x0 - pad + 0.5)), 0, size.width - 1);
  const int top = std::clamp(static_cast<int>(std::floor(y0 - pad + 0.5)), 0, size.height - 1);
  const int right = std::clamp(static_cast<int>(std::ceil(x1 + pad + 0.5)), left + 1, size.width);
  const int bottom = std::clamp(static_cast<int>(std::ceil(y1 + pad + 0.5)), top + 1, size.height);
  return {left, top, right - left, bottom - top};
}

enum class Marker { kCross, kCircle, kDiamond, kNoReturn };
struct LegendItem {
  Marker marker;
  std::string text;
  Rect chip;                 // canvas points
  double text_x = 0, y = 0;  // the text's left end, and the line's centre
};

struct Sizes {
  double title, panel, small;
  explicit Sizes(double font_pt)
      : title(text_pt(kTitleFont, kSmallFont, font_pt)),
        panel(text_pt(kPanelFont, kSmallFont, font_pt)),
        small(text_pt(kSmallFont, kSmallFont, font_pt)) {}
  double chip_width() const { return 2.2 * small; }
  // As tall as the circle marker with its halo at least.
  double chip_height() const { return std::max(1.2 * small, 2 * (kCircleRadius + kHalo) + 1); }
};

const char* const kLetters[2] = {"A", "B"};
// Short, so that the panels stay side by side at a text width (7 in); the captions say more.
const char* const kPanelTitles[2] = {"raw, best jaw angle", "smoothed by the kernel"};

struct Plan {
  GraspFunctionFigureLayout figure;
  Sizes sizes{0};
  std::vector<std::string> title;
  std::array<std::vector<std::string>, 2> captions;
  std::array<double, 2> caption_top{};
  std::string bar_label;
  std::vector<LegendItem> legend;
  double title_min_pt = 0;  // the panel titles' smallest size
};

std::string peak_text(const char* what, const std::string& e_name, double value) {
  return std::isfinite(value) ? format("%s: %s %.2f", what, e_name.c_str(), value)
                              : format("%s: none", what);
}

Plan plan(const cv::Mat& depth, const sessions::GraspFunction& f,
          const GraspFunctionFigureOptions& o) {
  Plan plan;
  plan.sizes = Sizes(o.font_pt);
  plan.title_min_pt = o.font_pt > 0 ? plan.sizes.panel : kMinOwnTitle;
  const Sizes& z = plan.sizes;
  GraspFunctionFigureLayout& l = plan.figure;
  l.crop = crop_of(f, depth.size());
  plan.bar_label = o.e_name;
  const double bar_room =
      kBarGap + kBarWidth +
      colorbar_labels_box({0, 0, kBarWidth, 100}, 0, 1, plan.bar_label, z.small).width + kMargin;
  const double asked = o.width_in * kPointsPerInch;
  // The panels are as wide as their titles at least, at the smallest size allowed (font_pt's, or
  // kMinOwnTitle's shrunk where no size is asked): the page widens rather than text shrinks more.
  const auto title_width = [&](int i) {
    return panel_title_width(kLetters[i], kPanelTitles[i], plan.title_min_pt);
  };
  l.columns = o.columns;
  const double panel_w =
      std::max({(asked - kMargin - (l.columns - 1) * kGap - bar_room) / l.columns,
                std::max(title_width(0), title_width(1)), kMinPanel});
  l.width_pt = kMargin + l.columns * panel_w + (l.columns - 1) * kGap + bar_room;
  l.scale = panel_w / l.crop.width;
  const double panel_h = l.crop.height * l.scale;

  TextStyle title{z.title};
  const std::string title_text = o.title.empty()
                                     ? format("grasp function: %s over %d x %d grasp centres",
                                              o.e_name.c_str(), f.raw.cols, f.raw.rows)
                                     : o.title;
  plan.title = wrap_words(title_text, title, l.width_pt - 2 * kMargin);
  TextStyle small{z.small};
  plan.captions[0] = wrap_words(
      format("grid step %d px, %zu grasps scored", f.step, f.grasps_scored), small, panel_w);
  plan.captions[1] = wrap_words(
      format("kernel sigma %.3g m = %.1f px at %.2f m; %s", o.sigma_m, f.sigma_px, f.grasp_depth,
             o.include_off_object ? "off-object grasps smoothed in" : "on-object grasps only"),
      small, panel_w);

  const double panel_band = measure_text("(A)", TextStyle{z.panel}).height() + 4 + 2;
  const double line = kLineSpacing * z.small;
  double y = kMargin + plan.title.size() * kLineSpacing * z.title + kTitleGap;
  for (int row = 0; row < 3 - l.columns; ++row) {
    y += panel_band;
    double captions_h = 0;
    for (int col = 0; col < l.columns; ++col) {
      const int i = row * l.columns + col;
      l.panels[i] = {kMargin + col * (panel_w + kGap), y, panel_w, panel_h};
      plan.caption_top[i] = y + panel_h + kCaptionGap;
      captions_h = std::max(captions_h, plan.captions[i].size() * line);
    }
    y += panel_h + kCaptionGap + captions_h + kRowGap;
  }
  l.colorbar = {kMargin + l.columns * panel_w + (l.columns - 1) * kGap + kBarGap, l.panels[0].y,
                kBarWidth, l.panels[1].y + panel_h - l.panels[0].y};

  // The legend's items in lines as wide as the page allows.
  std::vector<std::pair<Marker, std::string>> items = {
      {Marker::kCross, peak_text("raw peak", o.e_name, f.raw_peak_value)},
      {Marker::kCircle, peak_text("smoothed peak", "smoothed " + o.e_name, f.smoothed_peak_value)}};
  if (o.best) items.push_back({Marker::kDiamond, o.best->label});
  if (has_no_return(depth, l.crop)) items.push_back({Marker::kNoReturn, "no return"});
  const double item_h = std::max(z.chip_height(), measure_text("0", small).height());
  const double top = y, right = l.width_pt - kMargin;
  double x = kMargin, widest = 0;
  for (const auto& [marker, text] : items) {
    const double w = z.chip_width() + 4 + measure_text(text, small).width;
    if (x > kMargin && x + w > right) x = kMargin, y += item_h + 3;
    LegendItem item{marker, text, {}, 0, 0};
    item.y = y + item_h / 2;
    item.chip = {x, item.y - z.chip_height() / 2, z.chip_width(), z.chip_height()};
    item.text_x = x + z.chip_width() + 4;
    plan.legend.push_back(item);
    widest = std::max(widest, x + w);
    l.width_pt = std::max(l.width_pt, x + w + kMargin);  // a legend entry wider than the page
    x += w + kLegendSpacing;
  }
  l.legend = {kMargin, top, widest - kMargin, y + item_h - top};
  l.height_pt = y + item_h + kMargin;
  return plan;
}

// The panel's pixels over the crop as write_grasp_function_figure documents them: the heat of
// grid blended with the depth's shade, the depth's steps drawn as outlines.
Surface blended_surface(const cv::Mat& depth, const cv::Rect& crop, const cv::Mat& grid,
                        const sessions::GraspFunction& f, const Colormap& map) {
  const auto [lo, hi] = depth_range(depth(crop));
  const Colormap gray = Colormap::named("gray_r");
  Surface surface = make_surface(crop.width, crop.height);
  const auto mix = [](std::uint8_t heat, std::uint8_t shade) {
    return static_cast<std::uint8_t>(
        std::lround(kGraspFunctionHeatShare * heat + (1 - kGraspFunctionHeatShare) * shade));
  };
  // Nearer than the farthest return (the table, where there is one) by more than the step.
  const auto near = [&, hi = hi](int x, int y) {
    const float d =
        depth.at<float>(std::clamp(y, 0, depth.rows - 1), std::clamp(x, 0, depth.cols - 1));
    return d > 0 && d < hi - kGraspFunctionOutlineStep;
  };
  put_pixels(surface.get(), crop.height, crop.width, [&, lo = lo, hi = hi](int r, int c) {
    const int x = crop.x + c, y = crop.y + r;
    const bool object = near(x, y);
    if (near(x + 1, y) != object || near(x - 1, y) != object || near(x, y + 1) != object ||
        near(x, y - 1) != object)
      return kOutlineColor;
    const float d = depth.at<float>(y, x);
    const Rgb shade = d > 0 ? gray.at((d - lo) / (hi - lo)) : kNoReturnColor;
    const int row = static_cast<int>(std::floor((y - f.origin.y()) / f.step + 0.5));
    const int col = static_cast<int>(std::floor((x - f.origin.x()) / f.step + 0.5));
    if (row < 0 || col < 0 || row >= grid.rows || col >= grid.cols) return shade;
    const double e = grid.at<double>(row, col);
    if (!std::isfinite(e)) return shade;
    const Rgb heat = map.at(e);
    return Rgb{mix(heat.r, shade.r), mix(heat.g, shade.g), mix(heat.b, shade.b)};
  });
  return surface;
}

void stroke_haloed(cairo_t* cr, Rgb color) {
  for (const auto& [width, c] :
       {std::pair{kMarkerLine + 2 * kHalo, Rgb{255, 255, 255}}, std::pair{kMarkerLine, color}}) {
    cairo_set_line_width(cr, width);
    set_source(cr, c);
    cairo_stroke_preserve(cr);
  }
  cairo_new_path(cr);
}

void draw_marker(cairo_t* cr, Marker marker, double x, double y) {
  cairo_save(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  switch (marker) {
    case Marker::kCross:
      cairo_move_to(cr, x - kCrossArm, y - kCrossArm);
      cairo_line_to(cr, x + kCrossArm, y + kCrossArm);
      cairo_move_to(cr, x - kCrossArm, y + kCrossArm);
      cairo_line_to(cr, x + kCrossArm, y - kCrossArm);
      stroke_haloed(cr, kPeakColor);
      break;
    case Marker::kCircle:
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, kCircleRadius, 0, 2 * std::numbers::pi);
      stroke_haloed(cr, kPeakColor);
      break;
    case Marker::kDiamond:
      cairo_move_to(cr, x, y - kDiamondRadius);
      cairo_line_to(cr, x + kDiamondRadius, y);
      cairo_line_to(cr, x, y + kDiamondRadius);
      cairo_line_to(cr, x - kDiamondRadius, y);
      cairo_close_path(cr);
      set_source(cr, kBestColor);
      cairo_fill_preserve(cr);
      cairo_set_line_width(cr, 1.2);
      set_source(cr, {0, 0, 0});
      cairo_stroke(cr);
      break;
    case Marker::kNoReturn:
      break;
  }
  cairo_restore(cr);
}

// One panel: the blended pixels, then the markers (in points, clipped), the frame and the title.
void draw_panel(Canvas& canvas, const Plan& plan, std::size_t index, const cv::Mat& depth,
                const cv::Mat& grid, const Colormap& map, const sessions::GraspFunction& f,
                const GraspFunctionFigureOptions& o) {
  const GraspFunctionFigureLayout& l = plan.figure;
  cairo_t* cr = canvas.cr();
  const Rect& p = l.panels[index];
  const Surface pixels = blended_surface(depth, l.crop, grid, f, map);
  enter_image_panel(cr, p.x, p.y, p.width, p.height, l.scale, l.crop);
  cairo_set_source_surface(cr, pixels.get(), l.crop.x, l.crop.y);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  cairo_restore(cr);

  cairo_save(cr);
  cairo_rectangle(cr, p.x, p.y, p.width, p.height);
  cairo_clip(cr);
  if (o.best) {
    const Eigen::Vector2d at = l.to_canvas(index, o.best->center);
    draw_marker(cr, Marker::kDiamond, at.x(), at.y());
  }
  if (std::isfinite(f.raw_peak_value)) {
    const Eigen::Vector2d at = l.to_canvas(index, f.raw_peak);
    draw_marker(cr, Marker::kCross, at.x(), at.y());
  }
  if (std::isfinite(f.smoothed_peak_value)) {
    const Eigen::Vector2d at = l.to_canvas(index, f.smoothed_peak);
    draw_marker(cr, Marker::kCircle, at.x(), at.y());
  }
  cairo_restore(cr);
  draw_frame(canvas, p);
  canvas.mark(BoxKind::kPanel, p, std::string(kLetters[index]) + " " + kPanelTitles[index]);
  draw_panel_title(canvas, p, kLetters[index], kPanelTitles[index], plan.sizes.panel,
                   plan.title_min_pt);
  TextStyle caption{plan.sizes.small};
  caption.v_align = VAlign::kTop;
  for (std::size_t i = 0; i < plan.captions[index].size(); ++i)
    canvas.draw_text(p.x, plan.caption_top[index] + i * kLineSpacing * plan.sizes.small,
                     plan.captions[index][i], caption);
}

void check_grid(const cv::Mat& grid, const cv::Mat& raw, const char* name,
                const std::filesystem::path& out) {
  if (grid.type() != CV_64FC1 || grid.size() != raw.size())
    throw_file_error(out, format("the grasp function's %s grid must be %d x %d float64", name,
                                 raw.rows, raw.cols));
}

}  // namespace

Eigen::Vector2d GraspFunctionFigureLayout::to_canvas(std::size_t panel,
                                                     const Eigen::Vector2d& pixel) const {
  return panel_point(panels.at(panel), crop, scale, pixel);
}

GraspFunctionFigureLayout grasp_function_figure_layout(const cv::Mat& depth,
                                                       const sessions::GraspFunction& f,
                                                       const GraspFunctionFigureOptions& o) {
  return plan(depth, f, o).figure;
}

void write_grasp_function_figure(const cv::Mat& depth, const sessions::GraspFunction& f,
                                 const render::CameraIntrinsics& k,
                                 const GraspFunctionFigureOptions& o,
                                 const std::filesystem::path& out) {
  check_image_figure(depth, o.width_in, o.font_pt, out);
  if (o.columns != 1 && o.columns != 2)
    throw_file_error(out, format("columns must be 1 or 2, got %d", o.columns));
  if (f.raw.type() != CV_64FC1)
    throw_file_error(out, "the grasp function's raw grid must be float64");
  check_grid(f.smoothed, f.raw, "smoothed", out);
  if (f.step < 1)
    throw_file_error(out, format("the grasp function's step must be >= 1 pixel, got %d", f.step));
  const Colormap map = named_colormap(o.colormap, out);
  const Plan p = plan(depth, f, o);
  const GraspFunctionFigureLayout& l = p.figure;
  Canvas canvas(out, l.width_pt / kPointsPerInch, l.height_pt / kPointsPerInch, o.dpi);
  draw_panel(canvas, p, 0, depth, f.raw, map, f, o);
  draw_panel(canvas, p, 1, depth, f.smoothed, map, f, o);
  // One scale bar for both panels, which share the crop and the scale.
  draw_scale_bar(canvas, l.panels[1], depth, l.crop, l.scale, k, p.sizes.small);

  TextStyle title{p.sizes.title};
  title.v_align = VAlign::kTop;
  for (std::size_t i = 0; i < p.title.size(); ++i)
    canvas.draw_text(kMargin, kMargin + i * kLineSpacing * p.sizes.title, p.title[i], title);

  cairo_t* cr = canvas.cr();
  TextStyle text{p.sizes.small};
  text.v_align = VAlign::kCenter;
  text.within = true;
  canvas.mark(BoxKind::kLegend, l.legend, "legend");
  for (const LegendItem& item : p.legend) {
    canvas.fill_rect(item.chip, item.marker == Marker::kNoReturn ? kNoReturnColor : kChipColor);
    draw_marker(cr, item.marker, item.chip.x + item.chip.width / 2, item.y);
    canvas.draw_text(item.text_x, item.y, item.text, text);
  }

  draw_colorbar(canvas, l.colorbar, map, 0.0, 1.0, p.bar_label, p.sizes.small);
  canvas.mark(BoxKind::kColorbar, l.colorbar, "colour bar");
  canvas.save();
}

}  // namespace graspscope::overlays
