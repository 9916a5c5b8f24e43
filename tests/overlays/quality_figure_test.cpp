// The expected-quality figure: a grasp of known quality is drawn in the colour map's colour for
// it, the best grasp in red, and the figure writes as PNG and SVG.
#include "graspscope/overlays/quality_figure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/colormap.hpp"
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
