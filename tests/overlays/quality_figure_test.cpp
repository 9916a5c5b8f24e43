// The expected-quality figure: a grasp of known quality is drawn in the colour map's colour for
// it, the best grasp in red, and the figure writes as PNG and SVG.
#include "graspscope/overlays/quality_figure.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "graspscope/overlays/page_layout.hpp"
#include "test_support.hpp"

namespace graspscope::overlays {
namespace {

// Pixels within a small distance of colour c.
int count_near(const PngImage& image, Rgb c) {
  int n = 0;
  for (const Rgb& p : image.pixels)
    n += std::abs(p.r - c.r) + std::abs(p.g - c.g) + std::abs(p.b - c.b) <= 12;
  return n;
}

TEST(QualityFigure, GraspsTakeTheirQualitysColour) {
  testing::ScratchDir dir;
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.7));
  depth(cv::Rect(300, 220, 40, 40)) = 0.66;
  sessions::Grasp2D low, high;
  low.center = {320, 240};
  low.depth = 0.68;
  high = low;
  high.center = {320, 300};
  high.angle = 0.5;
  const Colormap viridis = Colormap::named("viridis");
  QualityFigureOptions o;
  o.highlight_best = false;
  write_quality_figure(depth, {low, high}, {0.1, 0.9}, render::primesense_intrinsics(), {}, o,
                       dir / "q.png");
  const PngImage image = read_png_image(dir / "q.png");
  EXPECT_GT(count_near(image, viridis.at(0.1)), 40);
  EXPECT_GT(count_near(image, viridis.at(0.9)), 40);
  // Highlighted, the best grasp is red instead.
  o.highlight_best = true;
  write_quality_figure(depth, {low, high}, {0.1, 0.9}, render::primesense_intrinsics(), {}, o,
                       dir / "best.png");
  const PngImage best = read_png_image(dir / "best.png");
  EXPECT_GT(count_near(best, {228, 26, 28}), 40);
  EXPECT_LT(count_near(best, viridis.at(0.9)), count_near(image, viridis.at(0.9)));
  write_quality_figure(depth, {low, high}, {0.1, 0.9}, render::primesense_intrinsics(), {}, o,
                       dir / "q.svg");
  EXPECT_EQ(testing::run_command("rsvg-convert -o " + testing::quoted(dir / "back.png") + " " +
                                 testing::quoted(dir / "q.svg"))
                .exit_code,
            0);
  EXPECT_THROW(write_quality_figure(depth, {low}, {0.1, 0.2}, render::primesense_intrinsics(), {},
                                    o, dir / "n.png"),
               Error);
}

TEST(QualityFigure, OnTheColourImageWithGlyphOptions) {
  testing::ScratchDir dir;
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.7));
  sessions::Grasp2D g;
  g.center = {320, 240};
  g.depth = 0.68;
  QualityFigureOptions o;
  o.highlight_best = false;
  o.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar(255, 0, 0));  // BGR: blue
  write_quality_figure(depth, {g}, {0.5}, render::primesense_intrinsics(), {}, o, dir / "c.png");
  const PngImage on_color = read_png_image(dir / "c.png");
  // Blue, faded towards white as the depth is: 0 + 0.45 (255 - 0), 255.
  const auto faded = static_cast<std::uint8_t>(std::lround(0.45 * 255));
  EXPECT_GT(count_near(on_color, {faded, faded, 255}), 10000);
  // Without the axis line and with a centre marker, the centre pixel keeps the grasp's colour
  // (the dot), and the jaw-axis midpoint between centre and jaw does not.
  o.glyph.axis_line = false;
  o.glyph.center_marker = true;
  o.classes = {3};
  write_quality_figure(depth, {g}, {0.5}, render::primesense_intrinsics(), {}, o, dir / "m.png");
  const PngImage marked = read_png_image(dir / "m.png");
  EXPECT_NE(testing::read_text(dir / "m.png"), testing::read_text(dir / "c.png"));
  const Rgb grasp = Colormap::named("viridis").at(0.5);
  EXPECT_GT(count_near(marked, grasp), 4);
  EXPECT_LT(count_near(marked, grasp), count_near(on_color, grasp));  // no axis line
  o.classes = {1, 2};
  EXPECT_THROW(write_quality_figure(depth, {g}, {0.5}, render::primesense_intrinsics(), {}, o,
                                    dir / "x.png"),
               Error);
  o.classes.clear();
  o.color = cv::Mat(10, 10, CV_8UC3);
  EXPECT_THROW(write_quality_figure(depth, {g}, {0.5}, render::primesense_intrinsics(), {}, o,
                                    dir / "x.png"),
               Error);
}

}  // namespace
}  // namespace graspscope::overlays

namespace graspscope::overlays {
namespace {

TEST(QualityFigure, VminVmaxMapEOntoTheColourMapAndAutoRangeSaysSo) {
  testing::ScratchDir dir;
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.7));
  sessions::Grasp2D g;
  g.center = {320, 240};
  g.depth = 0.68;
  QualityFigureOptions o;
  o.highlight_best = false;
  o.range = {0.2, 0.4};
  write_quality_figure(depth, {g}, {0.3}, render::primesense_intrinsics(), {}, o, dir / "r.png");
  const Colormap viridis = Colormap::named("viridis");
  // The panel's pixels only: the colour bar holds every colour.
  const QualityFigureLayout l =
      quality_figure_layout(depth, {g}, render::primesense_intrinsics(), o);
  auto in_panel = [&](const PngImage& png, Rgb c) {
    int n = 0;
    for (int y = static_cast<int>(l.panel.y * o.dpi / 72) + 2;
         y < static_cast<int>((l.panel.y + l.panel.height) * o.dpi / 72) - 2; ++y)
      for (int x = static_cast<int>(l.panel.x * o.dpi / 72) + 2;
           x < static_cast<int>((l.panel.x + l.panel.width) * o.dpi / 72) - 2; ++x) {
        const Rgb p = png.at(x, y);
        n += std::abs(p.r - c.r) + std::abs(p.g - c.g) + std::abs(p.b - c.b) <= 12;
      }
    return n;
  };
  const PngImage png = read_png_image(dir / "r.png");
  // E = 0.3 in [0.2, 0.4] takes the map's colour at (0.3 - 0.2) / (0.4 - 0.2) = 0.5.
  EXPECT_GT(in_panel(png, viridis.at(0.5)), 40);
  EXPECT_LT(in_panel(png, viridis.at(0.3)), 5);  // not its colour on the default range
  o.range = {};
  write_quality_figure(depth, {g}, {0.3}, render::primesense_intrinsics(), {}, o, dir / "d.png");
  EXPECT_GT(in_panel(read_png_image(dir / "d.png"), viridis.at(0.3)), 40);
  EXPECT_LT(in_panel(read_png_image(dir / "d.png"), viridis.at(0.5)), 5);
  // Fitted to E 0.1 and 0.45: the bar's label says so, its ticks stay within the data.
  o.range.fit_to_data = true;
  sessions::Grasp2D h = g;
  h.center = {320, 300};
  LayoutRecorder recorder;
  write_quality_figure(depth, {g, h}, {0.1, 0.45}, render::primesense_intrinsics(), {}, o,
                       dir / "a.png");
  ASSERT_EQ(recorder.pages().size(), 1u);
  bool said = false;
  for (const LayoutBox& b : recorder.pages().front().boxes)
    said = said || b.label == "expected quality (range fitted to the data)" ||
           b.label.find("fitted") != std::string::npos;
  EXPECT_TRUE(said);
  o.range = {0.5, 0.5};
  EXPECT_THROW(write_quality_figure(depth, {g}, {0.3}, render::primesense_intrinsics(), {}, o,
                                    dir / "bad.png"),
               Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.png"));
}

TEST(QualityFigure, IdsAreDrawnBesideTheirGraspsApartFromEachOther) {
  testing::ScratchDir dir;
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.7));
  std::vector<sessions::Grasp2D> grasps(3);
  for (int i = 0; i < 3; ++i) {
    grasps[i].center = {300.0 + 4 * i, 240.0};  // crowded: their labels must move apart
    grasps[i].depth = 0.68;
  }
  QualityFigureOptions o;
  o.ids = {7, 42, 1234};
  o.font_pt = 7;
  LayoutRecorder recorder;
  write_quality_figure(depth, grasps, {0.2, 0.5, 0.9}, render::primesense_intrinsics(), {}, o,
                       dir / "ids.png");
  ASSERT_EQ(recorder.pages().size(), 1u);
  const PageLayout& page = recorder.pages().front();
  std::vector<std::string> ids;
  for (const LayoutBox& b : page.boxes)
    if (b.kind == BoxKind::kText && b.within) ids.push_back(b.label);
  std::sort(ids.begin(), ids.end());
  const auto scale_bar = std::find_if(ids.begin(), ids.end(),
                                      [](const std::string& s) { return s.find(' ') != s.npos; });
  if (scale_bar != ids.end()) ids.erase(scale_bar);  // "2 cm"
  EXPECT_EQ(ids, (std::vector<std::string>{"1234", "42", "7"}));
  EXPECT_EQ(layout_problems(page, 7), std::vector<std::string>{});
}

TEST(QualityFigure, TheBestGraspsHighlightStandsOutOnEveryColourMap) {
  // Its rings (black, white) and core (red): for every colour of every map, one of them is far.
  auto l1 = [](Rgb a, Rgb b) {
    return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
  };
  for (const std::string& name : Colormap::names()) {
    const Colormap map = Colormap::named(name);
    for (int i = 0; i < 256; ++i) {
      const Rgb c = map.at((i + 0.5) / 256);
      const int far = std::max({l1(c, {0, 0, 0}), l1(c, {255, 255, 255}), l1(c, {228, 26, 28})});
      EXPECT_GE(far, 300) << name << " at " << i;
    }
  }
  // Drawn under turbo (whose top is a red), the best grasp shows its black and white rings.
  testing::ScratchDir dir;
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.7));
  sessions::Grasp2D g;
  g.center = {320, 240};
  g.depth = 0.68;
  QualityFigureOptions o;
  o.colormap = "turbo";
  write_quality_figure(depth, {g}, {1.0}, render::primesense_intrinsics(), {}, o, dir / "t.png");
  const PngImage png = read_png_image(dir / "t.png");
  const QualityFigureLayout l =
      quality_figure_layout(depth, {g}, render::primesense_intrinsics(), o);
  int white = 0, black = 0, red = 0;
  for (int y = static_cast<int>(l.panel.y * o.dpi / 72) + 3;
       y < static_cast<int>((l.panel.y + l.panel.height) * o.dpi / 72) - 3; ++y)
    for (int x = static_cast<int>(l.panel.x * o.dpi / 72) + 3;
         x < static_cast<int>((l.panel.x + l.panel.width * 0.6) * o.dpi / 72); ++x) {
      const Rgb c = png.at(x, y);
      white += l1(c, {255, 255, 255}) <= 12;
      black += l1(c, {0, 0, 0}) <= 150;  // the faded table is 345 from black
      red += l1(c, {228, 26, 28}) <= 12;
    }
  EXPECT_GT(white, 10);
  EXPECT_GT(black, 10);
  EXPECT_GT(red, 10);
}

}  // namespace
}  // namespace graspscope::overlays

namespace graspscope::overlays {
namespace {

TEST(QualityFigure, ByClassEachClassTakesItsValuesColourAndTheLegendCountsThem) {
  testing::ScratchDir dir;
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.7));
  std::vector<sessions::Grasp2D> grasps(3);
  for (int i = 0; i < 3; ++i) {
    grasps[i].center = {250.0 + 60 * i, 240.0};
    grasps[i].depth = 0.68;
  }
  QualityFigureOptions o;
  o.color_by_class = true;
  o.class_count = 6;
  o.classes = {0, 3, 3};
  o.highlight_best = false;
  LayoutRecorder recorder;
  write_quality_figure(depth, grasps, {0.1, 0.5, 0.6}, render::primesense_intrinsics(), {}, o,
                       dir / "c.png");
  const PageLayout& page = recorder.pages().at(0);
  std::vector<std::string> legend;
  for (const LayoutBox& b : page.boxes)
    if (b.kind == BoxKind::kText && b.label.rfind("class ", 0) == 0) legend.push_back(b.label);
  EXPECT_EQ(legend, (std::vector<std::string>{"class 0: 1", "class 1: 0", "class 2: 0",
                                              "class 3: 2", "class 4: 0", "class 5: 0"}));
  EXPECT_EQ(layout_problems(page), std::vector<std::string>{});
  // Class k of 6 takes viridis at k / 5, in the panel; E's colours are not drawn.
  const QualityFigureLayout l =
      quality_figure_layout(depth, grasps, render::primesense_intrinsics(), o);
  EXPECT_EQ(l.colorbar.width, 0);
  const PngImage png = read_png_image(dir / "c.png");
  const Colormap viridis = Colormap::named("viridis");
  auto in_panel = [&](Rgb c) {
    int n = 0;
    for (int y = static_cast<int>(l.panel.y * o.dpi / 72) + 2;
         y < static_cast<int>((l.panel.y + l.panel.height) * o.dpi / 72) - 2; ++y)
      for (int x = static_cast<int>(l.panel.x * o.dpi / 72) + 2;
           x < static_cast<int>((l.panel.x + l.panel.width) * o.dpi / 72) - 2; ++x) {
        const Rgb p = png.at(x, y);
        n += std::abs(p.r - c.r) + std::abs(p.g - c.g) + std::abs(p.b - c.b) <= 12;
      }
    return n;
  };
  EXPECT_GT(in_panel(viridis.at(0.0)), 20);
  EXPECT_GT(in_panel(viridis.at(0.6)), 40);
  EXPECT_LT(in_panel(viridis.at(0.5)), 5);
  o.classes = {0, 7, 3};
  EXPECT_THROW(write_quality_figure(depth, grasps, {0.1, 0.5, 0.6}, render::primesense_intrinsics(),
                                    {}, o, dir / "bad.png"),
               Error);
}

}  // namespace
}  // namespace graspscope::overlays
