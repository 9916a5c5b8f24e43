#include "graspscope/overlays/sampling_figure.hpp"

#include <cairo.h>

#include <algorithm>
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
constexpr double kMargin = 10, kGap = 8, kPanelTitleBand = 15, kMinPanel = 36;
constexpr double kLegendLine = 16, kChipWidth = 20, kChipHeight = 11, kLegendSpacing = 14;
constexpr double kPanelFont = 9, kSmallFont = 9;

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
  if (depth.empty() || depth.type() != CV_32FC1)
    throw_file_error(out, "the depth image must be a non-empty H x W float32 image of metres");
  const double least = 2 * kMargin + 2 * kGap + 3 * kMinPanel;
  if (!(o.width_in * kPointsPerInch > least))
    throw_file_error(out, format("width_in must be a number of inches above %.2f, got %g",
                                 least / kPointsPerInch, o.width_in));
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

double legend_top(const SamplingFigureLayout& l) { return l.panels[0].y + l.panels[0].height + 4; }

void draw_legend(Canvas& canvas, const SamplingFigureLayout& l,
                 const std::vector<LegendItem>& items) {
  cairo_t* cr = canvas.cr();
  TextStyle text{kSmallFont};
  text.v_align = VAlign::kCenter;
  const double y = legend_top(l) + kLegendLine / 2;
  double x = l.panels[0].x;
  for (const LegendItem& item : items) {
    const Rect chip{x, y - kChipHeight / 2, kChipWidth, kChipHeight};
    canvas.fill_rect(chip, item.marker == Marker::kNoReturn ? faded(kNoReturnColor) : kChipColor);
    if (item.marker != Marker::kNoReturn) {
      cairo_save(cr);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_set_line_width(cr, 1.2);
      set_source(cr, item.marker == Marker::kFree ? kFreeColor : kCollisionColor);
      draw_legend_glyph(cr, x + kChipWidth / 2, y);
      cairo_restore(cr);
    }
    canvas.draw_text(x + kChipWidth + 4, y, item.text, text);
    x += kChipWidth + 4 + measure_text(item.text, text).width + kLegendSpacing;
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
  SamplingFigureLayout l;
  l.crop = crop_of(depth, sample);
  l.width_pt = o.width_in * kPointsPerInch;
  const double panel_w = std::max(1.0, (l.width_pt - 2 * kMargin - 2 * kGap) / 3);
  l.scale = panel_w / l.crop.width;
  const double panel_h = l.crop.height * l.scale;
  for (int i = 0; i < 3; ++i)
    l.panels[i] = {kMargin + i * (panel_w + kGap), kMargin + kPanelTitleBand, panel_w, panel_h};
  const bool legend = !legend_of(depth, l.crop, sample, in_collision).empty();
  l.height_pt =
      legend ? legend_top(l) + kLegendLine + kMargin - 4 : l.panels[0].y + panel_h + kMargin;
  return l;
}

void write_sampling_figure(const cv::Mat& depth, const sessions::AntipodalSample& sample,
                           const std::vector<bool>& in_collision, const render::CameraIntrinsics& k,
                           const sessions::Gripper& gripper, const SamplingFigureOptions& o,
                           const std::filesystem::path& out) {
  check_input(depth, sample, in_collision, o, out);
  const SamplingFigureLayout l = sampling_figure_layout(depth, sample, in_collision, o);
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
  draw_scale_bar(canvas, l.panels[2], depth, l.crop, l.scale, k);

  // Short, so that they read at a column's width (3.5 in) too.
  const std::string titles[3] = {format("edge map: %zu px", sample.diagnostics.edge_pixels),
                                 "edge normals", format("%zu grasps", sample.grasps.size())};
  const std::string letters[3] = {"A", "B", "C"};
  double title_size = kPanelFont;  // one for all three, the largest that fits each
  for (std::size_t i = 0; i < 3; ++i)
    title_size = std::min(title_size,
                          panel_title_size(l.panels[i].width, letters[i], titles[i], kPanelFont));
  for (std::size_t i = 0; i < 3; ++i) {
    draw_frame(canvas, l.panels[i]);
    draw_panel_title(canvas, l.panels[i], letters[i], titles[i], title_size);
  }
  draw_legend(canvas, l, legend_of(depth, l.crop, sample, in_collision));
  canvas.save();
}

}  // namespace graspscope::overlays
