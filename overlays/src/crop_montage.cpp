#include "graspscope/overlays/crop_montage.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "cairo_image.hpp"
#include "figure_parts.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/colormap.hpp"

namespace graspscope::overlays {
namespace {

// SVG viewers smooth images whatever the pattern's filter (PDF keeps /Interpolate false): with
// each crop pixel this many image pixels, only the edges between them soften there.
constexpr int kUpsample = 4;

// Layout, points.
constexpr double kMargin = 8, kGap = 6, kRowGap = 6, kTitleBand = 20, kCaptionGap = 2;
constexpr double kTitleFont = 10, kMinTitleFont = 8, kCaptionFont = 8, kMinCaptionFont = 6.5;
constexpr double kLineSpacing = 1.25;  // of the font size

// A caption as set under its cell: its lines ('\n' breaks them) in one size, kCaptionFont shrunk
// to fit the cell's width down to kMinCaptionFont, and where a line still does not fit, wrapped
// at its spaces.
struct CaptionText {
  TextStyle style;
  std::vector<std::string> lines;
  double height() const { return lines.size() * kLineSpacing * style.size_pt; }
};

CaptionText set_caption(const std::string& caption, double width) {
  CaptionText text;
  text.style.size_pt = kCaptionFont;
  text.style.v_align = VAlign::kTop;
  std::vector<std::string> given;
  std::istringstream in(caption);
  for (std::string line; std::getline(in, line);) given.push_back(line);
  for (const std::string& line : given)
    text.style.size_pt = std::min(text.style.size_pt, fitted(line, text.style, width).size_pt);
  text.style.size_pt = std::max(text.style.size_pt, kMinCaptionFont);
  for (const std::string& line : given) {
    std::istringstream words(line);
    std::string wrapped;
    for (std::string word; words >> word;) {
      std::string longer = wrapped.empty() ? word : wrapped + " " + word;
      if (!wrapped.empty() && measure_text(longer, text.style).width > width) {
        text.lines.push_back(wrapped);
        longer = word;
      }
      wrapped = longer;
    }
    text.lines.push_back(wrapped);
  }
  return text;
}

// The title's style for a grid width_pt wide: shrunk to fit it, to kMinTitleFont at least (the
// figure widens beyond).
TextStyle title_style(const std::string& title, double width_pt) {
  TextStyle style{kTitleFont};
  style.v_align = VAlign::kTop;
  const double w = measure_text(title, style).width;
  if (w > width_pt) style.size_pt = std::max(kMinTitleFont, kTitleFont * width_pt / w);
  return style;
}

int columns_of(std::size_t crops, const CropMontageOptions& o) {
  return std::max(1, std::min<int>(o.columns, static_cast<int>(crops)));
}

double grid_width(std::size_t crops, const CropMontageOptions& o) {
  const int cols = columns_of(crops, o);
  return cols * o.cell_in * kPointsPerInch + (cols - 1) * kGap;
}

// The crop in gray_r over its own depth range, kUpsample image pixels a crop pixel.
Surface crop_surface(const cv::Mat& crop) {
  const auto [lo, hi] = depth_range(crop);
  const Colormap map = Colormap::named("gray_r");
  Surface surface = make_surface(crop.cols * kUpsample, crop.rows * kUpsample);
  put_pixels(surface.get(), crop.rows * kUpsample, crop.cols * kUpsample,
             [&, lo = lo, hi = hi](int r, int c) {
               const float d = crop.at<float>(r / kUpsample, c / kUpsample);
               return d > 0 ? map.at((d - lo) / (hi - lo)) : kNoReturnColor;
             });
  return surface;
}

}  // namespace

CropMontageLayout crop_montage_layout(const std::vector<cv::Mat>& crops,
                                      const std::vector<std::string>& captions,
                                      const std::string& title, const CropMontageOptions& o) {
  const int cols = columns_of(crops.size(), o);
  const int rows = std::max<int>(1, (static_cast<int>(crops.size()) + cols - 1) / cols);
  const double cell = o.cell_in * kPointsPerInch;
  double captions_h = kLineSpacing * kCaptionFont;  // a line at least, for rows without
  for (const std::string& caption : captions)
    captions_h = std::max(captions_h, set_caption(caption, cell).height());
  const double row_h = cell + kCaptionGap + captions_h + kRowGap;
  const double grid_w = grid_width(crops.size(), o);
  const double title_w = measure_text(title, title_style(title, grid_w)).width;
  CropMontageLayout l;
  l.width_pt = 2 * kMargin + std::max(grid_w, title_w);
  l.height_pt = kMargin + kTitleBand + rows * row_h - kRowGap + kMargin;
  // Cells on the PNG's pixel grid, so that the crops' pixels there are whole.
  for (std::size_t i = 0; i < crops.size(); ++i)
    l.cells.push_back({snapped(kMargin + static_cast<double>(i % cols) * (cell + kGap), o.dpi),
                       snapped(kMargin + kTitleBand + static_cast<double>(i / cols) * row_h, o.dpi),
                       cell, cell});
  return l;
}

void write_crop_montage(const std::vector<cv::Mat>& crops, const std::vector<std::string>& captions,
                        const std::string& title, const CropMontageOptions& o,
                        const std::filesystem::path& out) {
  GS_CHECK(crops.size() == captions.size(), "one caption per crop");
  if (o.columns < 1)
    throw_file_error(out, format("columns must be a positive number, got %d", o.columns));
  if (!(o.cell_in > 0 && std::isfinite(o.cell_in)))
    throw_file_error(out, format("cell_in must be a positive number of inches, got %g", o.cell_in));
  const auto first =
      std::find_if(crops.begin(), crops.end(), [](const cv::Mat& c) { return !c.empty(); });
  const int size = first == crops.end() ? 32 : first->cols;
  const CropMontageLayout l = crop_montage_layout(crops, captions, title, o);
  Canvas canvas(out, l.width_pt / kPointsPerInch, l.height_pt / kPointsPerInch, o.dpi);
  cairo_t* cr = canvas.cr();
  canvas.draw_text(kMargin, kMargin, title, title_style(title, grid_width(crops.size(), o)));

  for (std::size_t i = 0; i < crops.size(); ++i) {
    if (crops[i].empty()) continue;
    GS_CHECK(crops[i].type() == CV_32FC1 && crops[i].cols == size && crops[i].rows == size,
             "square float32 crops of one size");
    const Rect& cell = l.cells[i];
    const Surface crop = crop_surface(crops[i]);
    const double side = static_cast<double>(size) * kUpsample;
    cairo_save(cr);
    cairo_translate(cr, cell.x, cell.y);
    cairo_scale(cr, cell.width / side, cell.height / side);
    cairo_set_source_surface(cr, crop.get(), 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
    cairo_rectangle(cr, 0, 0, side, side);
    cairo_fill(cr);
    cairo_restore(cr);
    draw_frame(canvas, cell);
    const CaptionText text = set_caption(captions[i], cell.width);
    for (std::size_t line = 0; line < text.lines.size(); ++line)
      canvas.draw_text(
          cell.x, cell.y + cell.height + kCaptionGap + line * kLineSpacing * text.style.size_pt,
          text.lines[line], text.style);
  }
  canvas.save();
}

}  // namespace graspscope::overlays
