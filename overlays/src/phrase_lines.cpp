#include "phrase_lines.hpp"

#include <vector>

namespace graspscope::overlays {
namespace {

// text cut after each sep (kept but for its trailing space).
std::vector<std::string> split_after(const std::string& text, const std::string& sep) {
  std::vector<std::string> parts;
  for (std::size_t begin = 0;;) {
    const std::size_t at = text.find(sep, begin);
    if (at == std::string::npos) {
      parts.push_back(text.substr(begin));
      return parts;
    }
    parts.push_back(text.substr(begin, at + sep.size() - 1 - begin));
    begin = at + sep.size();
  }
}

// The parts joined by spaces into lines of width, greedily; empty where a part is wider.
std::vector<std::string> fill_lines(const std::vector<std::string>& parts, const TextStyle& style,
                                    double width) {
  std::vector<std::string> lines;
  for (const std::string& part : parts) {
    if (measure_text(part, style).width > width) return {};
    const std::string longer = lines.empty() ? part : lines.back() + " " + part;
    if (!lines.empty() && measure_text(longer, style).width <= width)
      lines.back() = longer;
    else
      lines.push_back(part);
  }
  return lines;
}

}  // namespace

TextBlock phrase_block(const std::string& text, TextStyle style, double width, int max_lines,
                       double min_pt) {
  const double largest = style.size_pt;
  // Whole phrases first, then words (never inside one: "0.691" stays whole).
  for (const std::string& sep : {std::string(", "), std::string(" ")}) {
    const std::vector<std::string> parts = split_after(text, sep);
    for (double size = largest; size >= std::min(min_pt, largest) - 1e-9; size -= 0.5) {
      style.size_pt = std::max(size, std::min(min_pt, largest));
      std::vector<std::string> lines = fill_lines(parts, style, width);
      if (!lines.empty() && static_cast<int>(lines.size()) <= max_lines)
        return {style, std::move(lines)};
    }
  }
  style.size_pt = largest;
  return fit_text_block(text, style, width, max_lines, min_pt);
}

}  // namespace graspscope::overlays
