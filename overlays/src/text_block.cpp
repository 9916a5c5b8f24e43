#include "text_block.hpp"

#include <algorithm>
#include <cstring>

#include "graspscope/core/error.hpp"

namespace graspscope::overlays {
namespace {

constexpr char kEllipsis[] = "\u2026";

bool breaks_after(char c) { return std::strchr("_-/:.", c) != nullptr; }

// text cut into pieces at its break points: each piece ends after a break character, or before a
// space (the spaces are dropped and remembered, so that a line joins its pieces as written).
struct Piece {
  std::string text;
  bool space_before = false;
};

std::vector<Piece> pieces_of(const std::string& text) {
  std::vector<Piece> pieces;
  Piece current;
  bool space = false;
  for (char c : text) {
    if (c == ' ') {
      if (!current.text.empty()) pieces.push_back(current);
      current = {};
      space = true;
      continue;
    }
    if (current.text.empty()) {
      current.space_before = space && !pieces.empty();
      space = false;
    }
    current.text += c;
    if (breaks_after(c)) {
      pieces.push_back(current);
      current = {};
    }
  }
  if (!current.text.empty()) pieces.push_back(current);
  return pieces;
}

// Byte offsets where UTF-8 code points start, and the end.
std::vector<std::size_t> code_point_starts(const std::string& text) {
  std::vector<std::size_t> starts;
  for (std::size_t i = 0; i < text.size(); ++i)
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) starts.push_back(i);
  starts.push_back(text.size());
  return starts;
}

// text with keep of its code points (starts: code_point_starts(text)), the extra one at the
// front, and "…" for those taken out of the middle.
std::string keep_ends(const std::string& text, const std::vector<std::size_t>& starts,
                      std::size_t keep) {
  const std::size_t points = starts.size() - 1, head = (keep + 1) / 2, tail = keep - head;
  return text.substr(0, starts[head]) + kEllipsis + text.substr(starts[points - tail]);
}

bool fits(const std::vector<std::string>& lines, const TextStyle& style, double width,
          int max_lines) {
  if (static_cast<int>(lines.size()) > max_lines) return false;
  return std::all_of(lines.begin(), lines.end(), [&](const std::string& line) {
    return measure_text(line, style).width <= width;
  });
}

}  // namespace

double TextBlock::width() const {
  double widest = 0;
  for (const std::string& line : lines) widest = std::max(widest, measure_text(line, style).width);
  return widest;
}

std::vector<std::string> wrap_text(const std::string& text, const TextStyle& style, double width) {
  std::vector<std::string> lines;
  std::string line;
  for (const Piece& piece : pieces_of(text)) {
    const std::string longer =
        line.empty() ? piece.text : line + (piece.space_before ? " " : "") + piece.text;
    if (!line.empty() && measure_text(longer, style).width > width) {
      lines.push_back(line);
      line = piece.text;
    } else {
      line = longer;
    }
  }
  lines.push_back(line);
  return lines;
}

std::string elide_middle(const std::string& text, const TextStyle& style, double width) {
  if (measure_text(text, style).width <= width) return text;
  const std::vector<std::size_t> starts = code_point_starts(text);
  for (std::size_t keep = std::max<std::size_t>(starts.size(), 2) - 2; keep > 0; --keep) {
    std::string elided = keep_ends(text, starts, keep);
    if (measure_text(elided, style).width <= width) return elided;
  }
  return kEllipsis;
}

TextBlock fit_text_block(const std::string& text, TextStyle style, double width, int max_lines,
                         double min_pt) {
  GS_CHECK(max_lines >= 1 && min_pt > 0, "a text block needs a line and a size");
  const double largest = style.size_pt;
  for (double size = largest; size >= std::min(min_pt, largest) - 1e-9; size -= 0.5) {
    style.size_pt = std::max(size, std::min(min_pt, largest));
    std::vector<std::string> lines = wrap_text(text, style, width);
    if (fits(lines, style, width, max_lines)) return {style, std::move(lines)};
  }
  style.size_pt = std::min(min_pt, largest);
  // Elided until it wraps into the lines there are: each code point taken out shortens it.
  const std::vector<std::size_t> starts = code_point_starts(text);
  for (std::size_t keep = std::max<std::size_t>(starts.size(), 2) - 2; keep > 0; --keep) {
    std::vector<std::string> lines = wrap_text(keep_ends(text, starts, keep), style, width);
    if (fits(lines, style, width, max_lines)) return {style, std::move(lines), true};
  }
  return {style, {kEllipsis}, true};
}

void draw_text_block(Canvas& canvas, double x, double top, const TextBlock& block) {
  TextStyle style = block.style;
  style.v_align = VAlign::kTop;
  const double step = kLineSpacing * style.size_pt;
  // The font's ascent and descent fill about 1.16 of the size: centre each line in its step.
  const double lead = (step - measure_text("0", style).height()) / 2;
  for (std::size_t i = 0; i < block.lines.size(); ++i)
    canvas.draw_text(x, top + lead + i * step, block.lines[i], style);
}

}  // namespace graspscope::overlays
