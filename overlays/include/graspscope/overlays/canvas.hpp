// The figure canvas every figure of the toolkit draws on: a page of W x H inches drawn in points
// (1/72 in) straight onto a PNG at the canvas's DPI, an SVG or a PDF, by the file's extension;
// text in DejaVu Sans; and PNG files read back as pixels.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "graspscope/overlays/colormap.hpp"
#include "graspscope/overlays/export.hpp"
#include "graspscope/overlays/page_layout.hpp"

// cairo's own declarations, so that this header does not need cairo's include path.
typedef struct _cairo cairo_t;
typedef struct _cairo_surface cairo_surface_t;

namespace graspscope::overlays {

inline constexpr double kPointsPerInch = 72.0;
inline constexpr char kFontFamily[] = "DejaVu Sans";

enum class LineStyle { kSolid, kDashed, kDotted };  // dashes as matplotlib's, scaled by width

enum class HAlign { kLeft, kCenter, kRight };
// kTop and kBottom are the font's ascent and descent (not the ink), so labels of one size line
// up whatever their letters; kCenter is halfway between them, about the middle of a digit.
enum class VAlign { kTop, kCenter, kBaseline, kBottom };

struct TextStyle {
  double size_pt = 10.0;
  bool bold = false;
  Rgb color{0, 0, 0};
  HAlign h_align = HAlign::kLeft;
  VAlign v_align = VAlign::kBaseline;
  double angle_deg = 0.0;  // counter-clockwise on the page, about the anchor point
  // Drawn on purpose within a panel or a legend (an id beside a grasp, a caption in a cell): the
  // page's layout lets it lie inside one (page_layout.hpp).
  bool within = false;
};

// Unrotated, in points: width is the advance, ascent and descent the font's (both >= 0).
struct TextSize {
  double width = 0.0, ascent = 0.0, descent = 0.0;
  double height() const { return ascent + descent; }
};

// Text in DejaVu Sans, unrotated, as any canvas draws it; alignment and angle are ignored.
GRASPSCOPE_OVERLAYS_API TextSize measure_text(std::string_view utf8, const TextStyle& style);

// A page side of `inches` in a PNG at dpi: round(inches * dpi) pixels, as a Canvas makes it.
GRASPSCOPE_OVERLAYS_API int png_pixels(double inches, double dpi);

// A figure file being drawn: a page of W x H inches in points, drawn straight onto the file's
// own surface, chosen by the extension (case-insensitive): .png (raster at the DPI, recorded in
// its pHYs chunk), .svg (vector; every text a <text> element in DejaVu Sans, which editors edit,
// as matplotlib's svg.fonttype = none) or .pdf (vector; real text in embedded subset fonts).
// save() writes it; the same drawing gives the same bytes.
class GRASPSCOPE_OVERLAYS_API Canvas {
 public:
  // matplotlib's default figure: 6.4 x 4.8 in at 100 dpi (640 x 480 px). Error naming the file
  // for another extension; Error when a size or the DPI is not positive and finite, or the raster
  // would exceed 32767 px a side. Nothing is written before save().
  explicit Canvas(std::filesystem::path file, double width_in = 6.4, double height_in = 4.8,
                  double dpi = 100.0);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  // The drawing context: user units are points, origin top-left, y down; the page starts white.
  // Its font is DejaVu Sans without hinting, so text measures the same on every output.
  cairo_t* cr() { return cr_; }
  double width_pt() const { return width_in_ * kPointsPerInch; }
  double height_pt() const { return height_in_ * kPointsPerInch; }
  double dpi() const { return dpi_; }
  int width_px() const;  // of the PNG: round(width_in * dpi)
  int height_px() const;

  // Writes the drawing in one atomic write, once; nothing may be drawn after. Error naming the
  // file on a failure.
  void save();

  // Shapes for the common cases; anything else through cr(). Both leave cr()'s state as it was.
  void fill_rect(const Rect& rect, Rgb color);
  void stroke_line(double x0_pt, double y0_pt, double x1_pt, double y1_pt, Rgb color,
                   double width_pt = 1.0, LineStyle style = LineStyle::kSolid);

  void draw_text(double x_pt, double y_pt, std::string_view utf8, const TextStyle& style);

  // Marks a region of the page (in cr()'s current user units) as a panel, colour bar or legend
  // of the figure's layout, named by label; texts are marked as they are drawn. A LayoutRecorder
  // on this thread receives the page's layout when it is saved (page_layout.hpp).
  void mark(BoxKind kind, const Rect& rect, std::string label);

 private:
  enum class Format { kPng, kSvg, kPdf };
  static Format format_of(const std::filesystem::path& path);  // Error naming it otherwise

  std::filesystem::path file_;
  Format format_;
  double width_in_, height_in_, dpi_;
  std::vector<std::uint32_t> pixels_;  // a PNG's, cairo's RGB24 rows
  std::string bytes_;                  // the SVG or PDF as cairo streams it, then the file's bytes
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  bool saved_ = false;
  std::vector<LayoutBox> layout_;       // what was drawn where, in page points
  std::vector<std::string> svg_texts_;  // an SVG's <text> elements, placed by save()

  // On SVG: the text's element, and its marker drawn with the user space at the anchor.
  void draw_svg_text(const std::string& text, const TextStyle& style, const TextSize& size,
                     double dx, double dy);

  // The page box (points) around user-space rectangle r under cr()'s current transformation.
  Rect page_box(const Rect& r) const;
};

// A PNG read back (through cairo) as opaque pixels, row-major.
struct PngImage {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;  // height x width
  Rgb at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
};
// Error naming the file when it is missing or not a PNG. Transparent pixels read as on white.
GRASPSCOPE_OVERLAYS_API PngImage read_png_image(const std::filesystem::path& path);

}  // namespace graspscope::overlays
