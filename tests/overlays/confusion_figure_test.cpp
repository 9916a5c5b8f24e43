// The confusion figure: each cell says the count and the row share of a matrix counted by hand
// from a few (truth, prediction) pairs, read back from the page's layout; the cells' text stays at
// the font size asked at a paper's width, where two models stack when a row cannot hold them; a
// width too small for the text is an error naming the smallest that is; the spread figure fits
// the size asked.
#include "graspscope/overlays/confusion_figure.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/figure_size.hpp"
#include "graspscope/overlays/page_layout.hpp"
#include "test_support.hpp"

namespace graspscope::overlays {
namespace {

using graspscope::testing::ScratchDir;

// truth, prediction over 3 classes: [0 0 1 1 1 2 2 2 2] vs [0 1 1 1 0 2 2 0 1].
const std::vector<std::vector<std::size_t>> kHandCounted{{1, 1, 0}, {1, 2, 0}, {1, 1, 2}};
const std::vector<std::string> kShares[3] = {
    {"50.0%", "50.0%", "0.0%"}, {"33.3%", "66.7%", "0.0%"}, {"25.0%", "25.0%", "50.0%"}};

bool centre_in(const Rect& box, const Rect& cell) {
  const double x = box.x + box.width / 2, y = box.y + box.height / 2;
  return x > cell.x && x < cell.x + cell.width && y > cell.y && y < cell.y + cell.height;
}

// The panels of the page and, per cell of the first, its texts in the order drawn.
std::vector<std::vector<std::vector<std::string>>> cell_texts(const PageLayout& page, std::size_t k,
                                                              Rect* grid) {
  for (const LayoutBox& b : page.boxes)
    if (b.kind == BoxKind::kPanel) {
      *grid = b.rect;
      break;
    }
  std::vector<std::vector<std::vector<std::string>>> texts(
      k, std::vector<std::vector<std::string>>(k));
  const double cell = grid->width / k;
  for (const LayoutBox& b : page.boxes) {
    if (b.kind != BoxKind::kText) continue;
    for (std::size_t t = 0; t < k; ++t)
      for (std::size_t p = 0; p < k; ++p)
        if (centre_in(b.rect, {grid->x + p * cell, grid->y + t * cell, cell, cell}))
          texts[t][p].push_back(b.label);
  }
  return texts;
}

TEST(ConfusionFigure, CellsSayTheHandCountedMatrixAndRowShares) {
  ScratchDir dir;
  const ConfusionPanel panel{"model", kHandCounted, 5.0 / 9, 6.0 / 9, 0.5};
  LayoutRecorder recorder;
  write_confusion_figure({panel}, {}, dir / "c.png");
  ASSERT_EQ(recorder.pages().size(), 1u);
  Rect grid;
  const auto texts = cell_texts(recorder.pages().front(), 3, &grid);
  EXPECT_GT(grid.width, 0);
  EXPECT_NEAR(grid.width, grid.height, 1e-6);
  for (std::size_t t = 0; t < 3; ++t)
    for (std::size_t p = 0; p < 3; ++p) {
      EXPECT_EQ(texts[t][p],
                (std::vector<std::string>{std::to_string(kHandCounted[t][p]), kShares[t][p]}))
          << "cell " << t << ", " << p;
    }
  EXPECT_TRUE(layout_problems(recorder.pages().front()).empty());
}

TEST(ConfusionFigure, AtAColumnsWidthTwoModelsStackWithTheirTextAtTheFontSize) {
  ScratchDir dir;
  std::vector<std::vector<std::size_t>> six(6, std::vector<std::size_t>(6, 0));
  for (std::size_t t = 0; t < 6; ++t) six[t][t] = 1234, six[t][(t + 1) % 6] = 17;
  ConfusionFigureOptions o;
  o.size = {kColumnWidthIn};
  o.font_pt = 7;
  LayoutRecorder recorder;
  write_confusion_figure({{"A", six, 0.9, 0.1, 0.8}, {"B", six, std::nullopt, 0.1, 0.8}}, o,
                         dir / "c.svg");
  ASSERT_EQ(recorder.pages().size(), 1u);
  const PageLayout& page = recorder.pages().front();
  EXPECT_NEAR(page.width_pt, kColumnWidthIn * kPointsPerInch, 0.005 * page.width_pt);
  std::vector<Rect> panels;
  for (const LayoutBox& b : page.boxes)
    if (b.kind == BoxKind::kPanel) panels.push_back(b.rect);
  ASSERT_EQ(panels.size(), 2u);
  EXPECT_GT(panels[1].y, panels[0].y + panels[0].height);  // one above the other
  for (const std::string& problem : layout_problems(page, 7)) ADD_FAILURE() << problem;
  // Too narrow for six cells of "100%" at 7 pt and their labels: the smallest width is named.
  o.size = {1.5};
  try {
    write_confusion_figure({{"A", six, 0.9, 0.1, 0.8}}, o, dir / "small.png");
    ADD_FAILURE() << "no error at 1.5 in";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the smallest width that holds them is"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "small.png"));
}

TEST(DifferenceFigure, FitsTheSizeAskedWithItsTextApart) {
  ScratchDir dir;
  DifferenceFigureOptions o;
  o.size = {kTextWidthIn, 2.5};
  o.font_pt = 8;
  LayoutRecorder recorder;
  write_difference_figure({{"A", {0, 1, 5, 20, 4, 1, 0}}, {"B", {0, 0, 3, 25, 3, 0, 0}}}, o,
                          dir / "d.pdf");
  ASSERT_EQ(recorder.pages().size(), 1u);
  const PageLayout& page = recorder.pages().front();
  EXPECT_NEAR(page.width_pt, kTextWidthIn * kPointsPerInch, 0.005 * page.width_pt);
  EXPECT_NEAR(page.height_pt, 2.5 * kPointsPerInch, 0.005 * page.height_pt);
  for (const std::string& problem : layout_problems(page, 8)) ADD_FAILURE() << problem;
  testing::expect_file_error(
      [&] {
        write_difference_figure({{"A", {1, 2, 3}}, {"B", {1}}}, {}, dir / "bad.png");
      },
      dir / "bad.png", "spreads differ in size");
}

}  // namespace
}  // namespace graspscope::overlays
