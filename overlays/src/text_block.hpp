// Labels set into a box of a given width: a name wrapped into a few lines, shrunk and, where it
// still runs over, elided in the middle, so that labels of many lengths sit side by side in a
// figure without meeting.
#pragma once

#include <string>
#include <vector>

#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/export.hpp"

namespace graspscope::overlays {

inline constexpr double kLineSpacing = 1.2;  // of the font size, between baselines

struct GRASPSCOPE_OVERLAYS_INTERNAL TextBlock {
  TextStyle style;                 // the size set; the caller's alignment and colour
  std::vector<std::string> lines;  // one at least
  bool elided = false;             // "…" stands for some of the text
  double width() const;            // of the widest line
  double height() const { return lines.size() * kLineSpacing * style.size_pt; }
};

// text's lines where it breaks at spaces (dropped) and after '_', '-', '/', ':' and '.' (kept at
// the line's end), greedily filling lines of width; a part wider than width is a line of its own.
GRASPSCOPE_OVERLAYS_INTERNAL std::vector<std::string> wrap_text(const std::string& text,
                                                                const TextStyle& style,
                                                                double width);

// text with code points taken out of its middle for "…", as short as needed to be at most width
// wide (just "…" where nothing else fits); text itself where it fits.
GRASPSCOPE_OVERLAYS_INTERNAL std::string elide_middle(const std::string& text,
                                                      const TextStyle& style, double width);

// text in at most max_lines lines no wider than width: at style's size where it fits, else at the
// largest size down to min_pt (in steps of 0.5 pt) where it does, else at min_pt elided in the
// middle before wrapping. Empty text is one empty line.
GRASPSCOPE_OVERLAYS_INTERNAL TextBlock fit_text_block(const std::string& text, TextStyle style,
                                                      double width, int max_lines, double min_pt);

// Draws the block's lines from top (the first line's ascent there), aligned at x as its style
// says horizontally.
void draw_text_block(Canvas& canvas, double x, double top, const TextBlock& block);

}  // namespace graspscope::overlays
