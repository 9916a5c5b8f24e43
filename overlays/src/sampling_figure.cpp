#include "graspscope/overlays/sampling_figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "cairo_image.hpp"
#include "figure_parts.hpp"
#include "grasp_glyph.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "scale_bar.hpp"

namespace graspscope::overlays {
namespace {

constexpr double kPadPixels = 25;       // image pixels shown around the edges
constexpr double kMinCropPixels = 120;  // the crop's side at least
constexpr std::size_t kMaxNormals = 300;
constexpr double kNormalPixels = 6;  // a normal's length, image pixels
constexpr double kDotPixels = 1.2;   // an edge point's radius, image pixels
constexpr Rgb kEdgeColor{255, 255, 255};
constexpr Rgb kNormalColor{31, 119, 180};
constexpr Rgb kGraspColor{230, 85, 13};
constexpr Rgb kFreeColor{44, 160, 44};
constexpr Rgb kCollisionColor{214, 39, 40};
constexpr Rgb kChipColor{175, 175, 175};  // legend samples on about the faded table's grey

// Lines, points.
constexpr double kNormalLine = 0.75, kGraspLine = 0.8;

// Layout, points.
constexpr double kMargin = 10, kGap = 8, kRowGap = 6, kMinPanel = 36, kPanelTitleBand = 15;
constexpr double kLegendSpacing = 14;
// The figure's own size of every text; font_pt where one is asked.
constexpr double kFont = 9;
constexpr double kMinOwnTitle = 6;  // the panel titles shrink to it at the figure's own size

// The edges' bounding box with kPadPixels around, square and at least kMinCropPixels a side
// where the image allows; pixel (x, y) covers [x - 0.5, x + 0.5].
cv::Rect crop_of(const cv::Mat& depth, const sessions::AntipodalSample& sample) {
  if (sample.edges.empty()) return {0, 0, depth.cols, depth.rows};
  double x0 = depth.cols, y0 = depth.rows, x1 = 0, y1 = 0;
  for (const auto& e : sample.edges) {
    x0 = std::min(x0, e.pixel.x()), y0 = std::min(y0, e.pixel.y());
    x1 = std::max(x1, e.pixel.x()), y1 = std::max(y1, e.pixel.y());
  }
  const double half =
      std::max({(x1 - x0) / 2 + kPadPixels, (y1 - y0) / 2 + kPadPixels, kMinCropPixels / 2});
  const double cx = (x0 + x1) / 2 + 0.5, cy = (y0 + y1) / 2 + 0.5;
  double left = cx - half, right = cx + half, top = cy - half, bottom = cy + half;
  fit_into(left, right, depth.cols);
  fit_into(top, bottom, depth.rows);
  const int w = std::clamp(static_cast<int>(std::lround(right - left)), 1, depth.cols);
  const int h = std::clamp(static_cast<int>(std::lround(bottom - top)), 1, depth.rows);
  return {std::clamp(static_cast<int>(std::lround(left)), 0, depth.cols - w),
          std::clamp(static_cast<int>(std::lround(top)), 0, depth.rows - h), w, h};
}

enum class Marker { kFree, kCollision, kNoReturn };
struct LegendItem {
  Marker marker;
  std::string text;
};

std::vector<LegendItem> legend_of(const cv::Mat& depth, const cv::Rect& crop,
                                  const sessions::AntipodalSample& sample,
                                  const std::vector<bool>& in_collision) {
  std::vector<LegendItem> items;
  if (!in_collision.empty()) {
    const auto collisions =
        static_cast<std::size_t>(std::count(in_collision.begin(), in_collision.end(), true));
    items.push_back({Marker::kFree, format("free: %zu", sample.grasps.size() - collisions)});
    items.push_back({Marker::kCollision, format("in collision: %zu", collisions)});
  }
  if (has_no_return(depth, crop)) items.push_back({Marker::kNoReturn, "no return"});
  return items;
}

void check_input(const cv::Mat& depth, const sessions::AntipodalSample& sample,
                 const std::vector<bool>& in_collision, const SamplingFigureOptions& o,
                 const std::filesystem::path& out) {
  check_image_figure(depth, o.width_in, o.font_pt, out);
  if (o.columns < 1 || o.columns > 3)
    throw_file_error(out, format("columns must be 1, 2 or 3, got %d", o.columns));
  if (!in_collision.empty() && in_collision.size() != sample.grasps.size())
    throw_file_error(out, format("one collision flag per grasp is needed: %zu flags for %zu grasps",
                                 in_collision.size(), sample.grasps.size()));
}

// Enters panel p in image pixel coordinates (pixel centres at integers); cairo_restore leaves it.
void enter_panel(cairo_t* cr, const SamplingFigureLayout& l, const Rect& p) {
  enter_image_panel(cr, p.x, p.y, p.width, p.height, l.scale, l.crop);
  cairo_translate(cr, 0.5, 0.5);
}

void draw_edges(cairo_t* cr, const sessions::AntipodalSample& sample) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_paint(cr);
  // Two pixels a side: the sampler finds edges on an image downsampled by 2.
  set_source(cr, kEdgeColor);
  for (const auto& e : sample.edges) cairo_rectangle(cr, e.pixel.x() - 1, e.pixel.y() - 1, 2, 2);
  cairo_fill(cr);
}

void draw_normals(cairo_t* cr, const sessions::AntipodalSample& sample, double scale) {
  // At most about kMaxNormals, evenly spread, so that each stays readable.
  const std::size_t stride = std::max<std::size_t>(1, sample.edges.size() / kMaxNormals);
  set_source(cr, kNormalColor);
  cairo_set_line_width(cr, kNormalLine / scale);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (std::size_t i = 0; i < sample.edges.size(); i += stride) {
    const auto& e = sample.edges[i];
    cairo_new_sub_path(cr);
    cairo_arc(cr, e.pixel.x(), e.pixel.y(), kDotPixels, 0, 2 * std::numbers::pi);
    cairo_fill(cr);
    cairo_move_to(cr, e.pixel.x(), e.pixel.y());
    cairo_line_to(cr, e.pixel.x() + kNormalPixels * e.normal.x(),
                  e.pixel.y() + kNormalPixels * e.normal.y());
    cairo_stroke(cr);
  }
}

// The candidates, in one colour or, given collisions, the free ones over the colliding ones.
void draw_candidates(cairo_t* cr, const sessions::AntipodalSample& sample,
                     const std::vector<bool>& in_collision, const render::CameraIntrinsics& k,
                     const sessions::Gripper& gripper, double scale) {
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  std::vector<GlyphStroke> strokes;
  for (const bool colliding : {true, false})
    for (std::size_t i = 0; i < sample.grasps.size(); ++i)
      if (in_collision.empty() ? !colliding : in_collision[i] == colliding)
        strokes.push_back({&sample.grasps[i],
                           in_collision.empty() ? kGraspColor
                           : colliding          ? kCollisionColor
                                                : kFreeColor,
                           kGraspLine / scale});
  draw_grasps(cr, strokes, k, gripper);
}

const char* const kLetters[3] = {"A", "B", "C"};

// Short, so that they read at a column's width (3.5 in) too.
std::array<std::string, 3> titles_of(const sessions::AntipodalSample& sample) {
  return {format("edge map: %zu px", sample.diagnostics.edge_pixels), "edge normals",
          format("%zu grasps", sample.grasps.size())};
}

struct PlacedItem {
  LegendItem item;
  Rect chip;
  double text_x = 0, y = 0;  // the text's left end, the line's centre
};

struct Plan {
  SamplingFigureLayout figure;
  double font = kFont;
  double title_min_pt = 0;  // the panel titles' smallest size
  std::array<std::string, 3> titles;
  std::vector<PlacedItem> legend;
};

Plan plan(const cv::Mat& depth, const sessions::AntipodalSample& sample,
          const std::vector<bool>& in_collision, const SamplingFigureOptions& o) {
  Plan p;
  p.font = o.font_pt > 0 ? o.font_pt : kFont;
  p.titles = titles_of(sample);
  SamplingFigureLayout& l = p.figure;
  l.crop = crop_of(depth, sample);
  const double asked = o.width_in * kPointsPerInch;
  // The panels are as wide as their titles at least, at the smallest size allowed (font_pt, or
  // shrunk to kMinOwnTitle at the figure's own size): the page widens rather than text shrinks.
  p.title_min_pt = o.font_pt > 0 ? p.font : kMinOwnTitle;
  double widest_title = 0;
  for (std::size_t i = 0; i < 3; ++i)
    widest_title =
        std::max(widest_title, panel_title_width(kLetters[i], p.titles[i], p.title_min_pt));
  l.columns = o.columns;
  const double panel_w = std::max(
      {(asked - 2 * kMargin - (l.columns - 1) * kGap) / l.columns, kMinPanel, widest_title});
  l.width_pt = 2 * kMargin + l.columns * panel_w + (l.columns - 1) * kGap;
  l.scale = panel_w / l.crop.width;
  const double panel_h = l.crop.height * l.scale;
  const double band =
      std::max(kPanelTitleBand, measure_text("(A)", TextStyle{p.font}).height() + 4.5);
  double y = kMargin;
  for (int i = 0; i < 3; ++i) {
    const int row = i / l.columns, col = i % l.columns;
    l.panels[i] = {kMargin + col * (panel_w + kGap),
                   kMargin + band + row * (band + panel_h + kRowGap), panel_w, panel_h};
    y = l.panels[i].y + panel_h;
  }
  const std::vector<LegendItem> items = legend_of(depth, l.crop, sample, in_collision);
  const TextStyle text{p.font};
  const double chip_w = 2.2 * p.font, chip_h = 1.2 * p.font;
  const double item_h = std::max(chip_h, measure_text("0", text).height());
  double x = kMargin, widest = kMargin;
  const double top = y + 4;
  y = top;
  for (const LegendItem& item : items) {
    const double w = chip_w + 4 + measure_text(item.text, text).width;
    if (x > kMargin && x + w > l.width_pt - kMargin) x = kMargin, y += item_h + 3;
    PlacedItem placed{
        item, {x, y + item_h / 2 - chip_h / 2, chip_w, chip_h}, x + chip_w + 4, y + item_h / 2};
    p.legend.push_back(placed);
    widest = std::max(widest, x + w);
    x += w + kLegendSpacing;
  }
  l.width_pt = std::max(l.width_pt, widest + kMargin);
  if (items.empty()) {
    l.height_pt = top - 4 + kMargin;
  } else {
    l.legend = {kMargin, top, widest - kMargin, y + item_h - top};
    l.height_pt = y + item_h + kMargin;
  }
  return p;
}

void draw_legend(Canvas& canvas, const Plan& p) {
  if (p.legend.empty()) return;
  cairo_t* cr = canvas.cr();
  TextStyle text{p.font};
  text.v_align = VAlign::kCenter;
  text.within = true;
  canvas.mark(BoxKind::kLegend, p.figure.legend, "legend");
  for (const PlacedItem& placed : p.legend) {
    const LegendItem& item = placed.item;
    canvas.fill_rect(placed.chip,
                     item.marker == Marker::kNoReturn ? faded(kNoReturnColor) : kChipColor);
    if (item.marker != Marker::kNoReturn) {
      cairo_save(cr);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_set_line_width(cr, 1.2);
      set_source(cr, item.marker == Marker::kFree ? kFreeColor : kCollisionColor);
      draw_legend_glyph(cr, placed.chip.x + placed.chip.width / 2, placed.y);
      cairo_restore(cr);
    }
    canvas.draw_text(placed.text_x, placed.y, item.text, text);
  }
}

}  // namespace

Eigen::Vector2d SamplingFigureLayout::to_canvas(std::size_t panel,
                                                const Eigen::Vector2d& pixel) const {
  return panel_point(panels.at(panel), crop, scale, pixel);
}

SamplingFigureLayout sampling_figure_layout(const cv::Mat& depth,
                                            const sessions::AntipodalSample& sample,
                                            const std::vector<bool>& in_collision,
                                            const SamplingFigureOptions& o) {
  return plan(depth, sample, in_collision, o).figure;
}

void write_sampling_figure(const cv::Mat& depth, const sessions::AntipodalSample& sample,
                           const std::vector<bool>& in_collision, const render::CameraIntrinsics& k,
                           const sessions::Gripper& gripper, const SamplingFigureOptions& o,
                           const std::filesystem::path& out) {
  check_input(depth, sample, in_collision, o, out);
  const Plan p = plan(depth, sample, in_collision, o);
  const SamplingFigureLayout& l = p.figure;
  Canvas canvas(out, l.width_pt / kPointsPerInch, l.height_pt / kPointsPerInch, o.dpi);
  cairo_t* cr = canvas.cr();
  const FadedDepth background = faded_depth(depth, l.crop);

  enter_panel(cr, l, l.panels[0]);
  draw_edges(cr, sample);
  cairo_restore(cr);
  enter_panel(cr, l, l.panels[1]);
  paint_faded_depth(cr, background);
  draw_normals(cr, sample, l.scale);
  cairo_restore(cr);
  enter_panel(cr, l, l.panels[2]);
  paint_faded_depth(cr, background);
  draw_candidates(cr, sample, in_collision, k, gripper, l.scale);
  cairo_restore(cr);
  draw_scale_bar(canvas, l.panels[2], depth, l.crop, l.scale, k, o.font_pt);

  for (std::size_t i = 0; i < 3; ++i) {
    draw_frame(canvas, l.panels[i]);
    canvas.mark(BoxKind::kPanel, l.panels[i], std::string(kLetters[i]) + " " + p.titles[i]);
    draw_panel_title(canvas, l.panels[i], kLetters[i], p.titles[i], p.font, p.title_min_pt);
  }
  draw_legend(canvas, p);
  canvas.save();
}

}  // namespace graspscope::overlays
