// Captions and titles set in lines at their phrases ("seeds: 200 candidates, best E 0.47"), so
// that a number such as "0.691 m" never breaks at its point.
#pragma once

#include <string>

#include "text_block.hpp"

namespace graspscope::overlays {

// text in at most max_lines lines no wider than width, broken only after ", " (kept as ","):
// at style's size where it fits, else at the largest size down to min_pt (steps of 0.5 pt) where
// it does; failing that, the same broken at any space; failing that, fit_text_block's lines.
TextBlock phrase_block(const std::string& text, TextStyle style, double width, int max_lines,
                       double min_pt);

}  // namespace graspscope::overlays
