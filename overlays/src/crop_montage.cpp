#include "graspscope/overlays/crop_montage.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

#include "cairo_image.hpp"
#include "chart.hpp"
#include "figure_parts.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/colormap.hpp"

namespace graspscope::overlays {
namespace {

// SVG viewers smooth images whatever the pattern's filter (PDF keeps /Interpolate false): with
// each crop pixel this many image pixels, only the edges between them soften there.
constexpr int kUpsample = 4;

// Layout, points.
constexpr double kMargin = 8, kGap = 6, kRowGap = 6, kTitleGap = 6, kCaptionGap = 2;
constexpr double kBarGap = 10, kBarWidth = 10;
// The montage's own sizes; at a paper's font_pt, scaled so that the captions are font_pt.
constexpr double kTitleFont = 10, kCaptionFont = 8;
constexpr double kLineSpacing = 1.25;  // of the font size
constexpr char kBarLabel[] = "depth (m)";

// Jaws: a line between the tips, a bar across each, kJawBar of the cell's side either way.
constexpr Rgb kJawColor{255, 127, 14};
constexpr double kJawLine = 1.2, kJawHalo = 0.8, kJawBar = 0.1;

struct Sizes {
  double title, caption;
  explicit Sizes(double font_pt)
      : title(text_pt(kTitleFont, kCaptionFont, font_pt)),
        caption(text_pt(kCaptionFont, kCaptionFont, font_pt)) {}
};

TextStyle caption_style(const Sizes& z) {
  TextStyle style{z.caption};
  style.v_align = VAlign::kTop;
  return style;
}

int columns_of(std::size_t crops, const CropMontageOptions& o) {
  return std::max(1, std::min<int>(o.columns, static_cast<int>(crops)));
}

// The nearest and the farthest return of all the crops, at least 1 mm apart; (0, 1) without.
std::pair<double, double> shared_range(const std::vector<cv::Mat>& crops) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const cv::Mat& crop : crops)
    for (int r = 0; r < crop.rows; ++r)
      for (int c = 0; c < crop.cols; ++c)
        if (const float d = crop.at<float>(r, c); d > 0)
          lo = std::min<double>(lo, d), hi = std::max<double>(hi, d);
  if (!std::isfinite(lo)) return {0.0, 1.0};
  return {lo, std::max(hi, lo + 1e-3)};
}

struct Plan {
  CropMontageLayout figure;
  Sizes sizes{0};
  std::vector<std::string> title;
  std::vector<std::vector<std::string>> captions;  // per crop, as set
};

Plan plan(const std::vector<cv::Mat>& crops, const std::vector<std::string>& captions,
          const std::string& title, const CropMontageOptions& o) {
  Plan p;
  p.sizes = Sizes(o.font_pt);
  CropMontageLayout& l = p.figure;
  const TextStyle caption = caption_style(p.sizes);
  // The cells are as wide as the widest word of a caption at least: text never shrinks.
  double side = o.cell_in * kPointsPerInch;
  for (const std::string& text : captions) {
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      l.caption_width_pt = std::max(l.caption_width_pt, measure_text(line, caption).width);
      std::istringstream words(line);
      for (std::string word; words >> word;)
        side = std::max(side, measure_text(word, caption).width);
    }
  }
  const int cols = columns_of(crops.size(), o);
  const int rows = std::max<int>(1, (static_cast<int>(crops.size()) + cols - 1) / cols);
  double captions_h = kLineSpacing * p.sizes.caption;  // a line at least, for rows without
  for (const std::string& text : captions) {
    p.captions.push_back(wrap_words(text, caption, side));
    captions_h = std::max(captions_h, p.captions.back().size() * kLineSpacing * p.sizes.caption);
  }
  std::tie(l.depth_lo, l.depth_hi) = shared_range(crops);
  const double grid_w = cols * side + (cols - 1) * kGap;
  const bool bar = !crops.empty();
  const double bar_room = bar ? kBarGap + kBarWidth +
                                    colorbar_labels_box({0, 0, kBarWidth, side}, l.depth_lo,
                                                        l.depth_hi, kBarLabel, p.sizes.caption)
                                        .width
                              : 0;
  l.width_pt = 2 * kMargin + grid_w + bar_room;
  TextStyle title_style{p.sizes.title};
  p.title = wrap_words(title, title_style, l.width_pt - 2 * kMargin);
  for (const std::string& line : p.title)  // a word wider than the page widens it
    l.width_pt = std::max(l.width_pt, 2 * kMargin + measure_text(line, title_style).width);
  const double top = kMargin + p.title.size() * kLineSpacing * p.sizes.title + kTitleGap;
  const double row_h = side + kCaptionGap + captions_h + kRowGap;
  l.height_pt = top + rows * row_h - kRowGap + kMargin;
  // Cells on the PNG's pixel grid, so that the crops' pixels there are whole.
  for (std::size_t i = 0; i < crops.size(); ++i)
    l.cells.push_back({snapped(kMargin + static_cast<double>(i % cols) * (side + kGap), o.dpi),
                       snapped(top + static_cast<double>(i / cols) * row_h, o.dpi), side, side});
  if (bar)
    l.colorbar = {kMargin + grid_w + kBarGap, l.cells.front().y, kBarWidth,
                  l.cells.back().y + side - l.cells.front().y};
  return p;
}

// The crop in gray_r over [lo, hi], kUpsample image pixels a crop pixel.
Surface crop_surface(const cv::Mat& crop, double lo, double hi) {
  const Colormap map = Colormap::named("gray_r");
  Surface surface = make_surface(crop.cols * kUpsample, crop.rows * kUpsample);
  put_pixels(surface.get(), crop.rows * kUpsample, crop.cols * kUpsample, [&](int r, int c) {
    const float d = crop.at<float>(r / kUpsample, c / kUpsample);
    return d > 0 ? map.at((d - lo) / (hi - lo)) : kNoReturnColor;
  });
  return surface;
}

// The jaws of a crop of `size` pixels drawn in cell: crop pixel p at cell + (p + 0.5) * per.
void draw_jaws(cairo_t* cr, const Rect& cell, int size, const std::array<Eigen::Vector2d, 2>& j) {
  const double per = cell.width / size;
  const Eigen::Vector2d a = {cell.x + (j[0].x() + 0.5) * per, cell.y + (j[0].y() + 0.5) * per};
  const Eigen::Vector2d b = {cell.x + (j[1].x() + 0.5) * per, cell.y + (j[1].y() + 0.5) * per};
  const Eigen::Vector2d axis = b - a;
  if (!(axis.norm() > 0)) return;
  const Eigen::Vector2d across =
      Eigen::Vector2d(-axis.y(), axis.x()).normalized() * (kJawBar * cell.width);
  cairo_save(cr);
  cairo_rectangle(cr, cell.x, cell.y, cell.width, cell.height);
  cairo_clip(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_move_to(cr, a.x(), a.y());
  cairo_line_to(cr, b.x(), b.y());
  for (const Eigen::Vector2d& tip : {a, b}) {
    cairo_move_to(cr, tip.x() - across.x(), tip.y() - across.y());
    cairo_line_to(cr, tip.x() + across.x(), tip.y() + across.y());
  }
  cairo_set_source_rgba(cr, 0, 0, 0, 0.6);
  cairo_set_line_width(cr, kJawLine + 2 * kJawHalo);
  cairo_stroke_preserve(cr);
  set_source(cr, kJawColor);
  cairo_set_line_width(cr, kJawLine);
  cairo_stroke(cr);
  cairo_restore(cr);
}

}  // namespace

CropMontageLayout crop_montage_layout(const std::vector<cv::Mat>& crops,
                                      const std::vector<std::string>& captions,
                                      const std::string& title, const CropMontageOptions& o) {
  return plan(crops, captions, title, o).figure;
}

void write_crop_montage(const std::vector<cv::Mat>& crops, const std::vector<std::string>& captions,
                        const std::string& title, const CropMontageOptions& o,
                        const std::filesystem::path& out) {
  GS_CHECK(crops.size() == captions.size(), "one caption per crop");
  if (o.columns < 1)
    throw_file_error(out, format("columns must be a positive number, got %d", o.columns));
  if (!(o.cell_in > 0 && std::isfinite(o.cell_in)))
    throw_file_error(out, format("cell_in must be a positive number of inches, got %g", o.cell_in));
  if (!(o.font_pt >= 0 && std::isfinite(o.font_pt)))
    throw_file_error(out,
                     format("font_pt must be 0 or a positive number of points, got %g", o.font_pt));
  if (!o.jaws.empty() && o.jaws.size() != crops.size())
    throw_file_error(out, format("one pair of jaws per crop is needed: %zu pairs for %zu crops",
                                 o.jaws.size(), crops.size()));
  const auto first =
      std::find_if(crops.begin(), crops.end(), [](const cv::Mat& c) { return !c.empty(); });
  const int size = first == crops.end() ? 32 : first->cols;
  const Plan p = plan(crops, captions, title, o);
  const CropMontageLayout& l = p.figure;
  Canvas canvas(out, l.width_pt / kPointsPerInch, l.height_pt / kPointsPerInch, o.dpi);
  cairo_t* cr = canvas.cr();
  TextStyle title_style{p.sizes.title};
  title_style.v_align = VAlign::kTop;
  for (std::size_t i = 0; i < p.title.size(); ++i)
    canvas.draw_text(kMargin, kMargin + i * kLineSpacing * p.sizes.title, p.title[i], title_style);

  const TextStyle caption = caption_style(p.sizes);
  for (std::size_t i = 0; i < crops.size(); ++i) {
    if (crops[i].empty()) continue;
    GS_CHECK(crops[i].type() == CV_32FC1 && crops[i].cols == size && crops[i].rows == size,
             "square float32 crops of one size");
    const Rect& cell = l.cells[i];
    const Surface crop = crop_surface(crops[i], l.depth_lo, l.depth_hi);
    const double side = static_cast<double>(size) * kUpsample;
    cairo_save(cr);
    cairo_translate(cr, cell.x, cell.y);
    cairo_scale(cr, cell.width / side, cell.height / side);
    cairo_set_source_surface(cr, crop.get(), 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
    cairo_rectangle(cr, 0, 0, side, side);
    cairo_fill(cr);
    cairo_restore(cr);
    if (!o.jaws.empty()) draw_jaws(cr, cell, size, o.jaws[i]);
    draw_frame(canvas, cell);
    canvas.mark(BoxKind::kPanel, cell, "crop " + std::to_string(i));
    for (std::size_t line = 0; line < p.captions[i].size(); ++line)
      canvas.draw_text(cell.x,
                       cell.y + cell.height + kCaptionGap + line * kLineSpacing * p.sizes.caption,
                       p.captions[i][line], caption);
  }
  if (l.colorbar.height > 0) {
    draw_colorbar(canvas, l.colorbar, Colormap::named("gray_r"), l.depth_lo, l.depth_hi, kBarLabel,
                  p.sizes.caption);
    canvas.mark(BoxKind::kColorbar, l.colorbar, "depth scale");
  }
  canvas.save();
}

}  // namespace graspscope::overlays
