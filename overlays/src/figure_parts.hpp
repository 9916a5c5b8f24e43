// Pieces the figures share: printf-style text, colour maps named by a figure's file, text shrunk
// to fit a width, panel titles "(A) ...", the frames around image panels, crops and their panels'
// points, and points snapped to a PNG's pixels.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <string>
#include <vector>

#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/colormap.hpp"

namespace graspscope::overlays {

inline constexpr Rgb kPanelFrameColor{80, 80, 80};

template <typename... Values>
std::string format(const char* pattern, Values... values) {
  std::string text(std::max(0, std::snprintf(nullptr, 0, pattern, values...)), '\0');
  std::snprintf(text.data(), text.size() + 1, pattern, values...);
  return text;
}

// Colormap::named(name), its Error naming out.
Colormap named_colormap(const std::string& name, const std::filesystem::path& out);

// style, its size shrunk (to min_pt at least) where text would not fit width.
TextStyle fitted(const std::string& text, TextStyle style, double width, double min_pt = 6);

// The width of draw_panel_title's text at size_pt, unshrunk.
double panel_title_width(const std::string& letter, const std::string& text, double size_pt);

// The size of draw_panel_title's text: size_pt, shrunk (to min_pt at least) to fit width.
double panel_title_size(double width, const std::string& letter, const std::string& text,
                        double size_pt, double min_pt = 6);

// "(A) " in bold, then the rest, size_pt, 4 pt above the panel, shrunk to its width where needed
// (to min_pt at least).
void draw_panel_title(Canvas& canvas, const Rect& panel, const std::string& letter,
                      const std::string& text, double size_pt, double min_pt = 6);

// text's lines broken at its spaces only (so that numbers such as 0.012 stay whole), each line
// filled greedily up to width; '\n' breaks a line; a word wider than width is a line of its own.
std::vector<std::string> wrap_words(const std::string& text, const TextStyle& style, double width);

// A figure's own text size own_pt where the smallest text asked is font_pt: all its sizes scaled
// so that its smallest, smallest_pt, is font_pt; its own sizes where font_pt is 0.
inline double text_pt(double own_pt, double smallest_pt, double font_pt) {
  return font_pt > 0 ? own_pt * font_pt / smallest_pt : own_pt;
}

// [lo, hi] moved into [0, limit], shrunk only where it is longer: a crop's span within an image.
void fit_into(double& lo, double& hi, double limit);

// The canvas point (points) of image pixel (x, y) in a panel that shows crop at scale points per
// image pixel, pixel centres at integers.
Eigen::Vector2d panel_point(const Rect& panel, const cv::Rect& crop, double scale,
                            const Eigen::Vector2d& pixel);

// The point nearest value_pt on the grid of a PNG's pixels at dpi, so that edges there are crisp.
double snapped(double value_pt, double dpi);

// Error naming out unless depth is a non-empty float32 image of metres, width_in a positive number
// of inches and font_pt 0 or a positive number of points: what a figure drawn on a depth image
// needs of its options.
void check_image_figure(const cv::Mat& depth, double width_in, double font_pt,
                        const std::filesystem::path& out);

// A 0.6 pt frame along the panel's edges.
void draw_frame(Canvas& canvas, const Rect& panel, Rgb color = kPanelFrameColor);

}  // namespace graspscope::overlays
