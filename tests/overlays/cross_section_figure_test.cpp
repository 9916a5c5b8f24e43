// The cross-section figure: the cells of one grid line, their raw and smoothed E drawn where the
// axes put them, the line through the smoothed peak by default, and lines outside the grid
// named.
#include "graspscope/overlays/cross_section_figure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "graspscope/core/error.hpp"
#include "test_support.hpp"

namespace graspscope::overlays {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int distance(Rgb a, Rgb b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
}

// 3 x 9 cells of 10 px from (20, 30): row 1 holds a raw plateau and a smoother bump, the
// smoothed peak at cell (1, 4); column 0 of row 1 has no value.
sessions::GraspFunction grid() {
  sessions::GraspFunction f;
  f.step = 10;
  f.origin = {20, 30};
  f.raw = cv::Mat(3, 9, CV_64FC1, cv::Scalar(0.0));
  f.smoothed = cv::Mat(3, 9, CV_64FC1, cv::Scalar(0.0));
  const double raw[9] = {kNaN, 0, 0.2, 0.8, 0.8, 0.8, 0.2, 0, 0};
  const double smoothed[9] = {kNaN, 0.05, 0.15, 0.3, 0.4, 0.3, 0.15, 0.05, 0};
  for (int c = 0; c < 9; ++c) {
    f.raw.at<double>(1, c) = raw[c];
    f.smoothed.at<double>(1, c) = smoothed[c];
  }
  f.raw.at<double>(2, 7) = 0.9;  // the raw peak, on another row
  f.raw_peak = f.cell_center(2, 7);
  f.raw_peak_value = 0.9;
  f.smoothed_peak = f.cell_center(1, 4);
  f.smoothed_peak_value = 0.4;
  f.sigma_px = 5;
  f.grasp_depth = 0.7;
  return f;
}

TEST(CrossSection, TakesTheCellsOfOneLineThroughTheSmoothedPeakByDefault) {
  const sessions::GraspFunction f = grid();
  const CrossSection s = cross_section(f, {});
  EXPECT_TRUE(s.line.along_row);
  EXPECT_EQ(s.line.index, 1);
  EXPECT_DOUBLE_EQ(s.across, 40);
  ASSERT_EQ(s.position.size(), 9u);
  for (int c = 0; c < 9; ++c) {
    EXPECT_DOUBLE_EQ(s.position[c], 20 + 10 * c);
    if (c == 0) continue;
    EXPECT_EQ(s.raw[c], f.raw.at<double>(1, c));
    EXPECT_EQ(s.smoothed[c], f.smoothed.at<double>(1, c));
  }
  EXPECT_TRUE(std::isnan(s.raw[0]));
  const CrossSection column = cross_section(f, {false, 7});
  ASSERT_EQ(column.position.size(), 3u);
  EXPECT_DOUBLE_EQ(column.across, 90);
  EXPECT_DOUBLE_EQ(column.position[2], 50);
  EXPECT_EQ(column.raw[2], 0.9);
  try {
    cross_section(f, {true, 3});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "row 3 is outside the grasp function's 3 x 9 grid (rows x columns)");
  }
}

TEST(CrossSectionFigure, CurvesPassThroughTheCellsValues) {
  testing::ScratchDir dir;
  const sessions::GraspFunction f = grid();
  CrossSectionFigureOptions o;
  write_cross_section_figure(f, o, dir / "s.png");
  const PngImage png = read_png_image(dir / "s.png");
  const CrossSectionFigureLayout l = cross_section_figure_layout(f, o);
  EXPECT_EQ(png.width, static_cast<int>(std::lround(l.width_pt / kPointsPerInch * o.dpi)));
  EXPECT_EQ(png.height, static_cast<int>(std::lround(l.height_pt / kPointsPerInch * o.dpi)));
  EXPECT_DOUBLE_EQ(l.y_lo, 0);
  const auto at = [&](double x, double y) {
    const double px = l.plot.x + (x - l.x_lo) / (l.x_hi - l.x_lo) * l.plot.width;
    const double py = l.plot.y + (1 - (y - l.y_lo) / (l.y_hi - l.y_lo)) * l.plot.height;
    return png.at(static_cast<int>(px * o.dpi / 72), static_cast<int>(py * o.dpi / 72));
  };
  const Rgb raw{31, 119, 180}, smoothed{214, 39, 40};
  // The raw dots at the plateau's cells, the thick smoothed line at its cells, where the other
  // curve is far.
  for (const int c : {3, 5}) {
    EXPECT_LE(distance(at(l.section.position[c], 0.8), raw), 40) << c;
    EXPECT_LE(distance(at(l.section.position[c], 0.3), smoothed), 40) << c;
  }
  EXPECT_LE(distance(at(l.section.position[4], 0.4), smoothed), 40);
  // Halfway between the plateau and the smoothed curve: the plot's white.
  EXPECT_LE(distance(at(l.section.position[3], 0.55), {255, 255, 255}), 20);
}

TEST(CrossSectionFigure, BadInputNamesTheFile) {
  testing::ScratchDir dir;
  const sessions::GraspFunction f = grid();
  CrossSectionFigureOptions o;
  o.line = {false, 9};
  testing::expect_file_error([&] { write_cross_section_figure(f, o, dir / "s.png"); },
                             dir / "s.png", "column 9 is outside the grasp function's 3 x 9 grid");
  o = {};
  o.width_in = 0;
  testing::expect_file_error([&] { write_cross_section_figure(f, o, dir / "s.png"); },
                             dir / "s.png", "width_in must be a positive number of inches, got 0");
  testing::expect_file_error([&] { write_cross_section_figure(f, {}, dir / "s.bmp"); },
                             dir / "s.bmp", "unknown figure format");
  EXPECT_FALSE(std::filesystem::exists(dir / "s.png"));
}

}  // namespace
}  // namespace graspscope::overlays
