#include "figure_parts.hpp"

#include <cmath>
#include <sstream>

#include "graspscope/core/error.hpp"

namespace graspscope::overlays {

Colormap named_colormap(const std::string& name, const std::filesystem::path& out) {
  try {
    return Colormap::named(name);
  } catch (const Error& e) {
    throw_file_error(out, e.what());
  }
}

TextStyle fitted(const std::string& text, TextStyle style, double width, double min_pt) {
  const double w = measure_text(text, style).width;
  if (w > width) style.size_pt = std::max(min_pt, style.size_pt * width / w);
  return style;
}

namespace {

std::string title_head(const std::string& letter) {
  std::string head = "(";
  return head.append(letter).append(") ");
}

}  // namespace

double panel_title_width(const std::string& letter, const std::string& text, double size_pt) {
  TextStyle bold{size_pt};
  bold.bold = true;
  return measure_text(title_head(letter), bold).width +
         measure_text(text, TextStyle{size_pt}).width;
}

double panel_title_size(double width, const std::string& letter, const std::string& text,
                        double size_pt, double min_pt) {
  const double w = panel_title_width(letter, text, size_pt);
  return w > width ? std::max(min_pt, size_pt * width / w) : size_pt;
}

void draw_panel_title(Canvas& canvas, const Rect& panel, const std::string& letter,
                      const std::string& text, double size_pt, double min_pt) {
  const std::string head = title_head(letter);
  TextStyle bold{panel_title_size(panel.width, letter, text, size_pt, min_pt)};
  bold.bold = true;
  bold.v_align = VAlign::kBottom;
  TextStyle plain = bold;
  plain.bold = false;
  const double y = panel.y - 4;
  canvas.draw_text(panel.x, y, head, bold);
  canvas.draw_text(panel.x + measure_text(head, bold).width, y, text, plain);
}

std::vector<std::string> wrap_words(const std::string& text, const TextStyle& style, double width) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string given; std::getline(in, given);) {
    std::istringstream words(given);
    std::string line;
    for (std::string word; words >> word;) {
      std::string longer = line.empty() ? word : line + " " + word;
      if (!line.empty() && measure_text(longer, style).width > width) {
        lines.push_back(line);
        longer = word;
      }
      line = longer;
    }
    lines.push_back(line);
  }
  if (lines.empty()) lines.emplace_back();
  return lines;
}

void fit_into(double& lo, double& hi, double limit) {
  if (hi - lo >= limit) {
    lo = 0, hi = limit;
    return;
  }
  if (lo < 0) hi -= lo, lo = 0;
  if (hi > limit) lo -= hi - limit, hi = limit;
}

Eigen::Vector2d panel_point(const Rect& panel, const cv::Rect& crop, double scale,
                            const Eigen::Vector2d& pixel) {
  return {panel.x + (pixel.x() - crop.x + 0.5) * scale,
          panel.y + (pixel.y() - crop.y + 0.5) * scale};
}

double snapped(double value_pt, double dpi) {
  const double px = dpi / kPointsPerInch;
  return std::round(value_pt * px) / px;
}

void check_image_figure(const cv::Mat& depth, double width_in, double font_pt,
                        const std::filesystem::path& out) {
  if (depth.empty() || depth.type() != CV_32FC1)
    throw_file_error(out, "the depth image must be a non-empty H x W float32 image of metres");
  if (!(width_in > 0 && std::isfinite(width_in)))
    throw_file_error(out, format("width_in must be a positive number of inches, got %g", width_in));
  if (!(font_pt >= 0 && std::isfinite(font_pt)))
    throw_file_error(out,
                     format("font_pt must be 0 or a positive number of points, got %g", font_pt));
}

void draw_frame(Canvas& canvas, const Rect& p, Rgb color) {
  canvas.stroke_line(p.x, p.y, p.x + p.width, p.y, color, 0.6);
  canvas.stroke_line(p.x, p.y + p.height, p.x + p.width, p.y + p.height, color, 0.6);
  canvas.stroke_line(p.x, p.y, p.x, p.y + p.height, color, 0.6);
  canvas.stroke_line(p.x + p.width, p.y, p.x + p.width, p.y + p.height, color, 0.6);
}

}  // namespace graspscope::overlays
