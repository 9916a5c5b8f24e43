#include "graspscope/overlays/grasp_grid_figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>

#include "cairo_image.hpp"
#include "chart.hpp"
#include "figure_parts.hpp"
#include "grasp_glyph.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "graspscope/overlays/glyph_style.hpp"
#include "text_block.hpp"

namespace graspscope::overlays {
namespace {

// Layout, points.
constexpr double kMargin = 8, kGap = 8, kRowGap = 8, kCaptionGap = 2, kLabelGap = 5;
constexpr double kTitleFont = 11, kMinTitleFont = 8, kTitleGap = 6;
constexpr double kNameFont = 9, kMinNameFont = 6.5, kCaptionFont = 8, kMinCaptionFont = 6;
constexpr int kColumnLines = 3, kTitleLines = 2, kMaxRowLines = 4;
constexpr double kMaxRowLabel = 90;  // 1.25 in: longer object names wrap, then shrink or elide
constexpr double kBarGap = 14, kBarWidth = 10, kMaxBar = 216;
constexpr char kBarLabel[] = "expected quality";
// Crops: grasp openings a side, and the least side in image pixels.
constexpr double kOpenings = 3, kMinCropPixels = 24;
constexpr double kHalo = 0.55;  // the glyph's outline each side of its line
constexpr Rgb kOutline{30, 30, 30}, kEmptyFrame{190, 190, 190}, kNoteInk{120, 120, 120};

std::string caption_of(const GraspGridCell& cell) {
  return cell.quality_class >= 0 ? format("E %.2f, class %d", cell.expected, cell.quality_class)
                                 : format("E %.2f", cell.expected);
}

void validate(const GraspGridFigure& f, const std::filesystem::path& out) {
  if (f.rows.empty() || f.columns.empty())
    throw_file_error(out, "a grasp grid needs a row and a column");
  if (f.cells.size() != f.rows.size() * f.columns.size())
    throw_file_error(out, format("%zu cells for %zu rows x %zu columns", f.cells.size(),
                                 f.rows.size(), f.columns.size()));
  if (!(std::isfinite(f.cell_in) && f.cell_in > 0))
    throw_file_error(out, format("cell_in must be a positive number of inches, got %g", f.cell_in));
  if (!(std::isfinite(f.dpi) && f.dpi > 0))
    throw_file_error(out, format("dpi must be a positive number, got %g", f.dpi));
  for (std::size_t i = 0; i < f.cells.size(); ++i) {
    const GraspGridCell& c = f.cells[i];
    if (c.depth.empty()) continue;
    const std::string where = format("cell (%s, %s)", f.rows[i / f.columns.size()].c_str(),
                                     f.columns[i % f.columns.size()].c_str());
    if (c.depth.type() != CV_32FC1)
      throw_file_error(out, where + ": the depth image must be float32 with one channel");
    if (!(c.expected >= 0 && c.expected <= 1))
      throw_file_error(out, where + format(": E must be in [0, 1], got %g", c.expected));
    if (!(c.grasp.center.allFinite() && std::isfinite(c.grasp.angle) &&
          std::isfinite(c.grasp.depth) && c.grasp.depth > 0))
      throw_file_error(out, where +
                                ": the grasp needs a finite centre and angle and a positive "
                                "depth");
  }
}

struct Texts {
  TextBlock title;
  std::vector<TextBlock> rows, columns, captions;  // captions: empty blocks for empty cells
  double row_label_width = 0;
};

// The names and captions; the title is set once the page's width is known.
Texts set_texts(const GraspGridFigure& f, double cell) {
  Texts t;
  // The row labels' column: as wide as the widest name on one line, kMaxRowLabel at most.
  const TextStyle row_style{kNameFont, false, {0, 0, 0}, HAlign::kRight};
  for (const std::string& name : f.rows)
    t.row_label_width = std::max(t.row_label_width, measure_text(name, row_style).width);
  t.row_label_width = std::min(t.row_label_width, kMaxRowLabel);
  const int row_lines =
      std::clamp(static_cast<int>(cell / (kLineSpacing * kNameFont)), 1, kMaxRowLines);
  for (const std::string& name : f.rows)
    t.rows.push_back(fit_text_block(name, row_style, t.row_label_width, row_lines, kMinNameFont));
  const TextStyle column_style{kNameFont, false, {0, 0, 0}, HAlign::kCenter};
  for (const std::string& name : f.columns)
    t.columns.push_back(
        fit_text_block(name, column_style, cell + kGap - 2, kColumnLines, kMinNameFont));
  const TextStyle caption_style{kCaptionFont, false, {0, 0, 0}, HAlign::kCenter};
  for (const GraspGridCell& c : f.cells)
    t.captions.push_back(
        c.depth.empty() ? TextBlock{caption_style, {}}
                        : fit_text_block(caption_of(c), caption_style, cell, 1, kMinCaptionFont));
  return t;
}

struct Grid {
  GraspGridLayout layout;
  Texts texts;
};

Grid lay_out(const GraspGridFigure& f) {
  const std::size_t rows = f.rows.size(), cols = f.columns.size();
  const double cell = f.cell_in * kPointsPerInch;
  const double grid_w = cols * cell + (cols - 1) * kGap;
  Grid g{{}, set_texts(f, cell)};
  Texts& t = g.texts;
  GraspGridLayout& l = g.layout;
  // Across: the row labels, the cells, the colour bar and its labels.
  const double left = kMargin + t.row_label_width + kLabelGap;
  const double bar_x = left + grid_w + kBarGap;
  // The bar's labels at no height: as wide as at any, as long as its label.
  const Rect bar_labels = colorbar_labels_box({bar_x, 0, kBarWidth, 0}, 0, 1, kBarLabel);
  l.width_pt = bar_labels.x + bar_labels.width + kMargin;

  // Down: the title over the cells and the colour bar, the column labels, the rows of cells.
  double top = kMargin;
  if (!f.title.empty()) {
    t.title = fit_text_block(f.title, {kTitleFont}, l.width_pt - kMargin - left, kTitleLines,
                             kMinTitleFont);
    l.title = {left, top, t.title.width(), t.title.height()};
    top += t.title.height() + kTitleGap;
  }
  double columns_h = 0;
  for (const TextBlock& b : t.columns) columns_h = std::max(columns_h, b.height());
  const double caption_h = kLineSpacing * kCaptionFont;
  const double row_pitch = cell + kCaptionGap + caption_h + kRowGap;
  const double grid_top = top + columns_h + kLabelGap;
  for (std::size_t i = 0; i < rows * cols; ++i) {
    const std::size_t r = i / cols, c = i % cols;
    const Rect box{snapped(left + c * (cell + kGap), f.dpi),
                   snapped(grid_top + r * row_pitch, f.dpi), cell, cell};
    l.cells.push_back(box);
    const TextBlock& caption = t.captions[i];
    l.captions.push_back(caption.lines.empty()
                             ? Rect{}
                             : Rect{box.x + (cell - caption.width()) / 2,
                                    box.y + cell + kCaptionGap, caption.width(), caption.height()});
  }
  for (std::size_t c = 0; c < cols; ++c) {
    const TextBlock& b = t.columns[c];
    l.column_labels.push_back({l.cells[c].x + (cell - b.width()) / 2,
                               grid_top - kLabelGap - b.height(), b.width(), b.height()});
  }
  for (std::size_t r = 0; r < rows; ++r) {
    const TextBlock& b = t.rows[r];
    const Rect& first = l.cells[r * cols];
    l.row_labels.push_back(
        {left - kLabelGap - b.width(), first.y + (cell - b.height()) / 2, b.width(), b.height()});
  }

  // The colour bar beside the first rows (kMaxBar at most), long enough for its label.
  const double cells_h = rows * row_pitch - kRowGap - kCaptionGap - caption_h;
  const double least_bar = bar_labels.height + 10;
  const double bar_h = std::clamp(cells_h, least_bar, std::max(kMaxBar, least_bar));
  l.colorbar = {snapped(bar_x, f.dpi), l.cells.front().y, kBarWidth, bar_h};
  l.colorbar_labels = colorbar_labels_box(l.colorbar, 0, 1, kBarLabel);
  const double grid_bottom = grid_top + rows * row_pitch - kRowGap;
  l.height_pt = std::max(grid_bottom, l.colorbar_labels.y + l.colorbar_labels.height) + kMargin;
  return g;
}

// The crops' side in image pixels: kOpenings of the widest grasp's opening.
double crop_side(const GraspGridFigure& f) {
  double side = kMinCropPixels;
  for (const GraspGridCell& c : f.cells)
    if (!c.depth.empty()) side = std::max(side, kOpenings * c.grasp.width_px(c.intrinsics));
  return std::ceil(side);
}

// The square crop of side pixels (fewer where the image is smaller) centred on the grasp, inside
// the image.
cv::Rect crop_of(const GraspGridCell& c, double side) {
  const double w = std::min<double>(side, std::min(c.depth.cols, c.depth.rows));
  double x0 = std::round(c.grasp.center.x() - w / 2), x1 = x0 + w;
  double y0 = std::round(c.grasp.center.y() - w / 2), y1 = y0 + w;
  fit_into(x0, x1, c.depth.cols);
  fit_into(y0, y1, c.depth.rows);
  return {static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(w), static_cast<int>(w)};
}

void draw_cell(Canvas& canvas, const GraspGridCell& c, const Rect& box, double side,
               const sessions::Gripper& gripper, const Colormap& map) {
  cairo_t* cr = canvas.cr();
  const cv::Rect crop = crop_of(c, side);
  const FadedDepth background = faded_depth(c.depth, crop);
  const double scale = box.width / crop.width;
  enter_image_panel(cr, box.x, box.y, box.width, box.height, scale, crop);
  cairo_translate(cr, 0.5, 0.5);  // pixel centres at integers
  paint_faded_depth(cr, background);
  // The glyph in its colour over a dark outline, so that light colours show on near (white)
  // depth too.
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  const double line = GlyphStyle{}.line_width;
  draw_grasps(cr,
              {{&c.grasp, kOutline, (line + 2 * kHalo) / scale},
               {&c.grasp, map.at(c.expected), line / scale}},
              c.intrinsics, gripper);
  cairo_restore(cr);
  draw_frame(canvas, box);
}

void draw_empty_cell(Canvas& canvas, const GraspGridCell& c, const Rect& box) {
  draw_frame(canvas, box, kEmptyFrame);
  TextStyle note{kNameFont, false, kNoteInk, HAlign::kCenter, VAlign::kCenter};
  note.within = true;  // said in the empty cell
  const std::string text = c.note.empty() ? "missing" : c.note;
  canvas.draw_text(box.x + box.width / 2, box.y + box.height / 2,
                   elide_middle(text, note, box.width - 4), note);
}

}  // namespace

GraspGridLayout grasp_grid_layout(const GraspGridFigure& f, const std::filesystem::path& out) {
  validate(f, out);
  return lay_out(f).layout;
}

void write_grasp_grid_figure(const GraspGridFigure& f, const std::filesystem::path& out) {
  validate(f, out);
  const Colormap map = named_colormap(f.colormap, out);
  const Grid g = lay_out(f);
  const GraspGridLayout& l = g.layout;
  const Texts& t = g.texts;
  Canvas canvas(out, l.width_pt / kPointsPerInch, l.height_pt / kPointsPerInch, f.dpi);
  if (!f.title.empty()) draw_text_block(canvas, l.title.x, l.title.y, t.title);
  const double side = crop_side(f);
  for (std::size_t i = 0; i < f.cells.size(); ++i) {
    const GraspGridCell& c = f.cells[i];
    const Rect& box = l.cells[i];
    canvas.mark(BoxKind::kPanel, box,
                f.rows[i / f.columns.size()] + ", " + f.columns[i % f.columns.size()]);
    if (c.depth.empty()) {
      draw_empty_cell(canvas, c, box);
      continue;
    }
    draw_cell(canvas, c, box, side, f.gripper, map);
    const Rect& caption = l.captions[i];
    draw_text_block(canvas, caption.x + caption.width / 2, caption.y, t.captions[i]);
  }
  for (std::size_t c = 0; c < f.columns.size(); ++c) {
    const Rect& r = l.column_labels[c];
    draw_text_block(canvas, r.x + r.width / 2, r.y, t.columns[c]);
  }
  for (std::size_t r = 0; r < f.rows.size(); ++r) {
    const Rect& box = l.row_labels[r];
    draw_text_block(canvas, box.x + box.width, box.y, t.rows[r]);
  }
  draw_colorbar(canvas, l.colorbar, map, 0.0, 1.0, kBarLabel);
  canvas.save();
}

}  // namespace graspscope::overlays
