#include "graspscope/overlays/canvas.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>

#include "cairo_image.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/heap_policy.hpp"
#include "png_encoder.hpp"

namespace graspscope::overlays {
namespace {

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// cairo names the SVG groups of source surfaces and images by a process-wide counter, so the same
// drawing gets other ids after other figures; number them by first appearance instead.
std::string renumber_svg_ids(const std::string& svg) {
  std::string out;
  out.reserve(svg.size());
  std::map<std::string, std::map<std::string, int>> ids;  // prefix -> old number -> new
  std::size_t i = 0;
  while (i < svg.size()) {
    bool replaced = false;
    if (svg[i] == '"' || svg[i] == '#') {
      for (const std::string prefix : {"surface", "image"}) {
        const std::size_t start = i + 1;
        if (svg.compare(start, prefix.size(), prefix) != 0) continue;
        std::size_t end = start + prefix.size();
        while (end < svg.size() && std::isdigit(static_cast<unsigned char>(svg[end]))) ++end;
        if (end == start + prefix.size() || end >= svg.size()) continue;
        if (svg[end] != '"' && svg[end] != ')') continue;
        auto& numbers = ids[prefix];
        const std::string old = svg.substr(start + prefix.size(), end - start - prefix.size());
        const int number = numbers.emplace(old, static_cast<int>(numbers.size()) + 1).first->second;
        out += svg[i];
        out += prefix;
        out += std::to_string(number);
        i = end;
        replaced = true;
        break;
      }
    }
    if (!replaced) out += svg[i++];
  }
  return out;
}

// SVG text: cairo 1.16 draws text on an SVG surface as glyph outlines, which no editor can edit.
// So on SVG a draw_text paints a marker where its text goes, in the drawing's order and under the
// clip in force (a nearly clear fill whose colour numbers the text, as cairo writes it), and
// save() puts a <text> element in place of each marker, as matplotlib's svg.fonttype = none.
constexpr double kMarkerAlpha = 1.0 / 128;
constexpr std::string_view kMarkerStart = "<path style=\" stroke:none;fill-rule:nonzero;fill:rgb(";
constexpr std::string_view kMarkerEnd = ");fill-opacity:0.0078125;\"";

Rgb marker_color(std::size_t index) {
  GS_CHECK(index < (1u << 24), "at most 2^24 texts on an SVG page");
  return {static_cast<std::uint8_t>(index >> 16), static_cast<std::uint8_t>(index >> 8),
          static_cast<std::uint8_t>(index)};
}

// The number of the marker whose colour cairo wrote as "R%,G%,B%", or npos.
std::size_t marker_index(std::string_view percentages) {
  std::size_t index = 0;
  for (int channel = 0; channel < 3; ++channel) {
    const std::size_t end = percentages.find('%');
    if (end == std::string_view::npos) return std::string_view::npos;
    const double value = std::strtod(std::string(percentages.substr(0, end)).c_str(), nullptr);
    index = index * 256 + static_cast<std::size_t>(std::lround(value / 100 * 255));
    percentages.remove_prefix(std::min(percentages.size(), end + 2));  // "%,"
  }
  return index;
}

// Each marker's <path .../> replaced by the element of its number.
std::string place_svg_texts(const std::string& svg, const std::vector<std::string>& texts) {
  std::string out;
  out.reserve(svg.size() + 64 * texts.size());
  std::size_t at = 0;
  while (true) {
    const std::size_t start = svg.find(kMarkerStart, at);
    if (start == std::string::npos) break;
    const std::size_t colour = start + kMarkerStart.size();
    const std::size_t colour_end = svg.find(kMarkerEnd, colour);
    const std::size_t line_end = svg.find('\n', colour);
    if (colour_end == std::string::npos || colour_end > line_end) {  // another translucent fill
      out.append(svg, at, line_end - at);
      at = line_end;
      continue;
    }
    const std::size_t index =
        marker_index(std::string_view(svg).substr(colour, colour_end - colour));
    GS_CHECK(index < texts.size(), "an SVG text marker numbers a text drawn");
    const std::size_t element_end = svg.find("/>", colour_end);
    GS_CHECK(element_end < line_end, "cairo writes a fill on one line");
    out.append(svg, at, start - at);
    out += texts[index];
    at = element_end + 2;
  }
  out.append(svg, at, std::string::npos);
  return out;
}

// A number for an SVG attribute: at most 3 decimals, no trailing zeros, no "-0".
std::string svg_number(double value) {
  char buffer[64];
  const auto [end, error] =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, 3);
  GS_CHECK(error == std::errc(), "a number fits 64 characters");
  std::string text(buffer, end);
  while (text.back() == '0') text.pop_back();
  if (text.back() == '.') text.pop_back();
  return text == "-0" ? "0" : text;
}

std::string xml_escaped(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        // XML 1.0 has no control characters but tab, line feed and carriage return.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r')
          out += "&#xFFFD;";
        else
          out += c;
    }
  }
  return out;
}

// cairo's user-to-page matrix as an SVG transform: a translation and a rotation where it is one.
std::string svg_transform(const cairo_matrix_t& m) {
  const std::string translate = "translate(" + svg_number(m.x0) + " " + svg_number(m.y0) + ")";
  constexpr double kEps = 1e-9;
  const bool rotation = std::abs(m.xx - m.yy) < kEps && std::abs(m.xy + m.yx) < kEps &&
                        std::abs(m.xx * m.xx + m.yx * m.yx - 1) < kEps;
  if (!rotation)
    return "matrix(" + svg_number(m.xx) + " " + svg_number(m.yx) + " " + svg_number(m.xy) + " " +
           svg_number(m.yy) + " " + svg_number(m.x0) + " " + svg_number(m.y0) + ")";
  const double degrees = std::atan2(m.yx, m.xx) * 180 / std::numbers::pi;
  const std::string angle = svg_number(degrees);
  return angle == "0" ? translate : translate + " rotate(" + angle + ")";
}

std::string svg_color(Rgb color) {
  constexpr char kHex[] = "0123456789abcdef";
  std::string text = "#";
  for (const std::uint8_t c : {color.r, color.g, color.b}) {
    text += kHex[c >> 4];
    text += kHex[c & 15];
  }
  return text;
}

void check_status(cairo_status_t status, const std::filesystem::path& path, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw_file_error(path,
                     std::string("cannot render ") + what + ": " + cairo_status_to_string(status));
}

void set_line_style(cairo_t* cr, LineStyle style, double width) {
  // matplotlib's patterns, scaled by the line width as it does.
  const double w = std::max(width, 1.0);
  if (style == LineStyle::kDashed) {
    const std::array<double, 2> dashes{3.7 * w, 1.6 * w};
    cairo_set_dash(cr, dashes.data(), 2, 0);
  } else if (style == LineStyle::kDotted) {
    const std::array<double, 2> dashes{1 * w, 1.65 * w};
    cairo_set_dash(cr, dashes.data(), 2, 0);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0);
  }
}

void select_font(cairo_t* cr, const TextStyle& style) {
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                         style.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, style.size_pt);
}

void require_positive(double value, const char* what) {
  if (!(std::isfinite(value) && value > 0)) {
    std::ostringstream text;
    text << "figure " << what << " must be positive, got " << value;
    throw Error(text.str());
  }
}

// Unhinted outlines and metrics: text is laid out in points and must keep its size at any scale.
void set_unhinted_font(cairo_t* cr) {
  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
  cairo_set_font_options(cr, options);
  cairo_font_options_destroy(options);
  select_font(cr, TextStyle{});
}

}  // namespace

Canvas::Format Canvas::format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return Format::kPng;
  if (ext == ".svg") return Format::kSvg;
  if (ext == ".pdf") return Format::kPdf;
  throw_file_error(path, (ext.empty() ? std::string("no file extension")
                                      : "unknown figure format \"" + ext + "\"") +
                             "; expected .png, .svg or .pdf");
}

Canvas::Canvas(std::filesystem::path file, double width_in, double height_in, double dpi)
    : file_(std::move(file)),
      format_(format_of(file_)),
      width_in_(width_in),
      height_in_(height_in),
      dpi_(dpi) {
  // A figure's raster and PNG buffers are megabytes each: from the heap, reused by the next
  // figure, they cost nothing; as fresh pages mapped for each, their faults cost more than the
  // PNG encoding.
  keep_large_buffers_in_heap();
  require_positive(width_in, "width (in)");
  require_positive(height_in, "height (in)");
  require_positive(dpi, "DPI");
  if (width_in * dpi > kMaxImageSide || height_in * dpi > kMaxImageSide) {
    std::ostringstream text;
    text << "figure of " << width_in << " x " << height_in << " in at " << dpi << " dpi exceeds "
         << kMaxImageSide << " px a side";
    throw Error(text.str());
  }
  // Drawn straight onto the file's own surface: pixels at the DPI for PNG, a page in points for
  // SVG and PDF, streamed into bytes_ until save().
  if (format_ == Format::kPng) {
    // The page starts white: the pixels filled once, rather than cleared by cairo and painted.
    const int stride = cairo_format_stride_for_width(CAIRO_FORMAT_RGB24, width_px());
    pixels_.assign(static_cast<std::size_t>(stride / 4) * height_px(), 0xFFFFFFFFu);
    surface_ =
        cairo_image_surface_create_for_data(reinterpret_cast<unsigned char*>(pixels_.data()),
                                            CAIRO_FORMAT_RGB24, width_px(), height_px(), stride);
  } else if (format_ == Format::kSvg) {
    surface_ =
        cairo_svg_surface_create_for_stream(append_to_string, &bytes_, width_pt(), height_pt());
  } else {
    surface_ =
        cairo_pdf_surface_create_for_stream(append_to_string, &bytes_, width_pt(), height_pt());
    // cairo stamps a PDF with the time it was made unless the date is set; empty leaves it out.
    cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATE_DATE, "");
  }
  cr_ = cairo_create(surface_);
  if (format_ == Format::kPng) cairo_scale(cr_, dpi / kPointsPerInch, dpi / kPointsPerInch);
  set_unhinted_font(cr_);
  if (format_ != Format::kPng) {
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_paint(cr_);
  }
  cairo_set_source_rgb(cr_, 0, 0, 0);
}

Canvas::~Canvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

int png_pixels(double inches, double dpi) { return static_cast<int>(std::lround(inches * dpi)); }

int Canvas::width_px() const { return png_pixels(width_in_, dpi_); }
int Canvas::height_px() const { return png_pixels(height_in_, dpi_); }

void Canvas::save() {
  GS_CHECK(!saved_, "a canvas is saved once");
  saved_ = true;
  if (format_ == Format::kPng) {
    bytes_ = encode_png(surface_, dpi_);
  } else {
    cairo_surface_finish(surface_);
    check_status(cairo_surface_status(surface_), file_, format_ == Format::kSvg ? "SVG" : "PDF");
    if (format_ == Format::kSvg) bytes_ = place_svg_texts(renumber_svg_ids(bytes_), svg_texts_);
  }
  write_file_atomically(file_, bytes_);
  if (LayoutRecorder* recorder = LayoutRecorder::active())
    recorder->add({file_, width_pt(), height_pt(), std::move(layout_)});
}

void Canvas::fill_rect(const Rect& rect, Rgb color) {
  cairo_save(cr_);
  set_source(cr_, color);
  cairo_rectangle(cr_, rect.x, rect.y, rect.width, rect.height);
  cairo_fill(cr_);
  cairo_restore(cr_);
}

void Canvas::stroke_line(double x0_pt, double y0_pt, double x1_pt, double y1_pt, Rgb color,
                         double width_pt, LineStyle style) {
  cairo_save(cr_);
  set_source(cr_, color);
  cairo_set_line_width(cr_, width_pt);
  set_line_style(cr_, style, width_pt);
  cairo_new_path(cr_);
  cairo_move_to(cr_, x0_pt, y0_pt);
  cairo_line_to(cr_, x1_pt, y1_pt);
  cairo_stroke(cr_);
  cairo_restore(cr_);
}

TextSize measure_text(std::string_view utf8, const TextStyle& style) {
  // One small context per thread: text measures the same on every surface (unhinted metrics).
  struct Meter {
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1);
    cairo_t* cr = cairo_create(surface);
    Meter() { set_unhinted_font(cr); }
    ~Meter() {
      cairo_destroy(cr);
      cairo_surface_destroy(surface);
    }
  };
  thread_local Meter meter;
  select_font(meter.cr, style);
  const std::string text(utf8);
  cairo_text_extents_t text_extents;
  cairo_text_extents(meter.cr, text.c_str(), &text_extents);
  cairo_font_extents_t font_extents;
  cairo_font_extents(meter.cr, &font_extents);
  return {text_extents.x_advance, font_extents.ascent, font_extents.descent};
}

void Canvas::draw_text(double x_pt, double y_pt, std::string_view utf8, const TextStyle& style) {
  const TextSize size = measure_text(utf8, style);
  double dx = 0, dy = 0;
  switch (style.h_align) {
    case HAlign::kLeft:
      break;
    case HAlign::kCenter:
      dx = -size.width / 2;
      break;
    case HAlign::kRight:
      dx = -size.width;
      break;
  }
  switch (style.v_align) {
    case VAlign::kTop:
      dy = size.ascent;
      break;
    case VAlign::kCenter:
      dy = (size.ascent - size.descent) / 2;
      break;
    case VAlign::kBaseline:
      break;
    case VAlign::kBottom:
      dy = -size.descent;
      break;
  }
  const std::string text(utf8);
  cairo_save(cr_);
  cairo_translate(cr_, x_pt, y_pt);
  cairo_rotate(cr_, -style.angle_deg * std::numbers::pi / 180.0);
  if (!text.empty())
    layout_.push_back({.kind = BoxKind::kText,
                       .rect = page_box({dx, dy - size.ascent, size.width, size.height()}),
                       .label = text,
                       .size_pt = style.size_pt,
                       .within = style.within});
  if (format_ == Format::kSvg) {
    if (!text.empty()) draw_svg_text(text, style, size, dx, dy);
  } else {
    select_font(cr_, style);
    set_source(cr_, style.color);
    cairo_move_to(cr_, dx, dy);
    cairo_show_text(cr_, text.c_str());
    cairo_new_path(cr_);
  }
  cairo_restore(cr_);
}

void Canvas::draw_svg_text(const std::string& text, const TextStyle& style, const TextSize& size,
                           double dx, double dy) {
  // The element, drawn at the anchor (the user space's origin here) with the anchor's alignment,
  // so that an editor keeps it aligned as the text changes.
  cairo_matrix_t matrix;
  cairo_get_matrix(cr_, &matrix);
  const char* anchor = style.h_align == HAlign::kLeft     ? "start"
                       : style.h_align == HAlign::kCenter ? "middle"
                                                          : "end";
  std::string element = "<text xml:space=\"preserve\" transform=\"" + svg_transform(matrix) +
                        "\" x=\"0\" y=\"" + svg_number(dy) + "\" font-family=\"" + kFontFamily +
                        "\" font-size=\"" + svg_number(style.size_pt) + "\"";
  if (style.bold) element += " font-weight=\"bold\"";
  element += " fill=\"" + svg_color(style.color) + "\"";
  if (style.h_align != HAlign::kLeft) {
    element += " text-anchor=\"";
    element += anchor;
    element += '"';
  }
  element += '>';
  element += xml_escaped(text);
  element += "</text>";
  // Its marker covers the text's box and a margin for ink beyond it, so that the clip cairo
  // writes for it (the clip in force cut to the marker) holds the whole text.
  const double margin = style.size_pt / 2;
  const Rgb number = marker_color(svg_texts_.size());
  cairo_set_source_rgba(cr_, number.r / 255.0, number.g / 255.0, number.b / 255.0, kMarkerAlpha);
  cairo_rectangle(cr_, dx - margin, dy - size.ascent - margin, size.width + 2 * margin,
                  size.height() + 2 * margin);
  cairo_fill(cr_);
  svg_texts_.push_back(std::move(element));
}

void Canvas::mark(BoxKind kind, const Rect& rect, std::string label) {
  layout_.push_back({.kind = kind, .rect = page_box(rect), .label = std::move(label)});
}

Rect Canvas::page_box(const Rect& r) const {
  // A PNG's device units are its pixels; the page is in points.
  const double points_per_unit = format_ == Format::kPng ? kPointsPerInch / dpi_ : 1.0;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool first = true;
  for (const auto& [x, y] :
       {std::pair{r.x, r.y}, std::pair{r.x + r.width, r.y}, std::pair{r.x, r.y + r.height},
        std::pair{r.x + r.width, r.y + r.height}}) {
    double dx = x, dy = y;
    cairo_user_to_device(cr_, &dx, &dy);
    dx *= points_per_unit, dy *= points_per_unit;
    x0 = first ? dx : std::min(x0, dx), x1 = first ? dx : std::max(x1, dx);
    y0 = first ? dy : std::min(y0, dy), y1 = first ? dy : std::max(y1, dy);
    first = false;
  }
  return {x0, y0, x1 - x0, y1 - y0};
}

PngImage read_png_image(const std::filesystem::path& path) {
  require_readable_file(path);
  cairo_surface_t* png = cairo_image_surface_create_from_png(path.string().c_str());
  const cairo_status_t status = cairo_surface_status(png);
  if (status != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(png);
    throw_file_error(path, std::string("cannot read PNG: ") + cairo_status_to_string(status));
  }
  PngImage image;
  image.width = cairo_image_surface_get_width(png);
  image.height = cairo_image_surface_get_height(png);
  // Composite onto white so that every format (RGB, RGBA, grey) reads as opaque RGB.
  const Surface rgb = make_surface(image.width, image.height);
  cairo_t* cr = cairo_create(rgb.get());
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_surface(cr, png, 0, 0);
  cairo_paint(cr);
  cairo_destroy(cr);
  cairo_surface_destroy(png);
  cairo_surface_flush(rgb.get());
  const unsigned char* data = cairo_image_surface_get_data(rgb.get());
  const int stride = cairo_image_surface_get_stride(rgb.get());
  image.pixels.resize(static_cast<std::size_t>(image.width) * image.height);
  for (int y = 0; y < image.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
    for (int x = 0; x < image.width; ++x) {
      const std::uint32_t p = row[x];
      image.pixels[static_cast<std::size_t>(y) * image.width + x] =
          Rgb{static_cast<std::uint8_t>(p >> 16), static_cast<std::uint8_t>(p >> 8),
              static_cast<std::uint8_t>(p)};
    }
  }
  return image;
}

}  // namespace graspscope::overlays
