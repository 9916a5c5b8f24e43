// Labels set into a width: wrapped at spaces and after separators, shrunk before elided, elided
// in the middle to the width, and never wider than asked.
#include "text_block.hpp"

#include <gtest/gtest.h>

#include <string>

namespace graspscope::overlays {
namespace {

const std::string kEllipsis = "\u2026";

double width_of(const std::string& text, double size_pt) {
  return measure_text(text, TextStyle{size_pt}).width;
}

TEST(TextBlock, WrapsAtSpacesAndAfterSeparators) {
  const TextStyle style{9};
  // Each part alone: every break point used, separators kept at the end of their line.
  const auto parts = wrap_text("onnx:guant_six class-model/v2.onnx", style, 1);
  EXPECT_EQ(parts, (std::vector<std::string>{"onnx:", "guant_", "six", "class-", "model/", "v2.",
                                             "onnx"}));
  // Room for everything: one line, written as given.
  EXPECT_EQ(wrap_text("a b_c", style, 1000), (std::vector<std::string>{"a b_c"}));
  // Greedy: as much on a line as fits.
  const double w = width_of("mug_with_a_", 9) + 0.01;
  const auto lines = wrap_text("mug_with_a_very_long_name", style, w);
  EXPECT_EQ(lines, (std::vector<std::string>{"mug_with_a_", "very_long_", "name"}));
  for (const auto& line : lines) EXPECT_LE(width_of(line, 9), w);
}

TEST(TextBlock, ElidesTheMiddleToTheWidth) {
  const TextStyle style{9};
  const std::string name = "onnx:assets/models/guant_six_class.onnx";
  EXPECT_EQ(elide_middle(name, style, 1000), name);
  for (double w : {20.0, 50.0, 90.0, 140.0}) {
    const std::string e = elide_middle(name, style, w);
    EXPECT_LE(width_of(e, 9), w) << w;
    const std::size_t at = e.find(kEllipsis);
    ASSERT_NE(at, std::string::npos) << e;
    // Its ends are the name's ends, the head at most one longer than the tail.
    const std::string head = e.substr(0, at), tail = e.substr(at + kEllipsis.size());
    EXPECT_EQ(name.compare(0, head.size(), head), 0) << e;
    EXPECT_EQ(name.compare(name.size() - tail.size(), tail.size(), tail), 0) << e;
    EXPECT_LE(head.size() - tail.size(), 1u) << e;
    // And as long as fits: keeping one more character would not.
    const std::size_t keep = head.size() + tail.size() + 1, more_head = (keep + 1) / 2;
    const std::string longer =
        name.substr(0, more_head) + kEllipsis + name.substr(name.size() - (keep - more_head));
    EXPECT_GT(width_of(longer, 9), w) << e;
  }
  // Multi-byte code points are never cut.
  const std::string umlauts = "\u00e4\u00f6\u00fc\u00e4\u00f6\u00fc\u00e4\u00f6\u00fc";
  const std::string e = elide_middle(umlauts, style, width_of(umlauts, 9) * 0.6);
  const std::size_t at = e.find(kEllipsis);
  ASSERT_NE(at, std::string::npos) << e;
  for (const std::string& end : {e.substr(0, at), e.substr(at + kEllipsis.size())}) {
    ASSERT_EQ(end.size() % 2, 0u) << e;  // whole two-byte code points: 0xC3, then 0x80-0xBF
    for (std::size_t i = 0; i < end.size(); i += 2)
      EXPECT_EQ(static_cast<unsigned char>(end[i]), 0xC3);
  }
}

TEST(TextBlock, ShrinksBeforeEliding) {
  const std::string name = "uniform_random_baseline";
  // Two lines at 9 pt do not fit 30 pt; at a smaller size they do, unelided.
  const double w = width_of("baseline", 9) - 1;
  const TextBlock shrunk = fit_text_block(name, TextStyle{9}, w, 3, 6);
  EXPECT_FALSE(shrunk.elided);
  EXPECT_LT(shrunk.style.size_pt, 9);
  EXPECT_GE(shrunk.style.size_pt, 6);
  std::string joined;
  for (const auto& line : shrunk.lines) joined += line;
  EXPECT_EQ(joined, name);
  EXPECT_LE(shrunk.width(), w);
  EXPECT_NEAR(shrunk.height(), shrunk.lines.size() * kLineSpacing * shrunk.style.size_pt, 1e-12);
  // One line of 25 pt holds it only elided, at the smallest size.
  const TextBlock elided = fit_text_block(name, TextStyle{9}, 25, 1, 6);
  EXPECT_TRUE(elided.elided);
  EXPECT_EQ(elided.style.size_pt, 6);
  ASSERT_EQ(elided.lines.size(), 1u);
  EXPECT_NE(elided.lines[0].find(kEllipsis), std::string::npos);
  EXPECT_LE(elided.width(), 25);
  // Fits as it is: unchanged.
  const TextBlock same = fit_text_block("pawn", TextStyle{9}, 100, 1, 6);
  EXPECT_EQ(same.style.size_pt, 9);
  EXPECT_EQ(same.lines, std::vector<std::string>{"pawn"});
  EXPECT_FALSE(same.elided);
  EXPECT_EQ(fit_text_block("", TextStyle{9}, 10, 1, 6).lines, std::vector<std::string>{""});
}

}  // namespace
}  // namespace graspscope::overlays
