// The grasp-function figure: each pixel of the raw and the smoothed panel is the documented mix
// of its cell's heat colour and the depth's gray_r shade, the objects outlined, NaN cells and
// no-return pixels show the shade alone, both peaks are marked in both panels; the same input
// gives the same bytes, SVG and PDF render back, and bad input names the file.
#include "graspscope/overlays/grasp_function_figure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "test_support.hpp"

namespace graspscope::overlays {
namespace {

constexpr Rgb kRed{228, 26, 28};
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int distance(Rgb a, Rgb b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
}

// kGraspFunctionHeatShare (0.6) of the heat colour, 0.4 of the depth's shade, rounded.
Rgb blend(Rgb heat, Rgb shade) {
  auto f = [](int a, int b) { return static_cast<std::uint8_t>(std::lround(0.6 * a + 0.4 * b)); };
  return {f(heat.r, shade.r), f(heat.g, shade.g), f(heat.b, shade.b)};
}

// A 320 x 240 table at 0.70 m (black in gray_r: the far end) with a box at 0.60 m in the lower
// right (white: the near end), a ramp from 0.69 m to 0.62 m left to right, and a patch without
// returns in the upper left.
cv::Mat scene() {
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(0.70));
  depth(cv::Rect(250, 170, 60, 60)) = 0.60;
  for (int y = 85; y < 135; ++y)
    for (int x = 60; x < 200; ++x) depth.at<float>(y, x) = 0.69f - 0.0005f * (x - 60);
  depth(cv::Rect(25, 25, 10, 10)) = 0.0f;
  return depth;
}

// 5 x 7 cells of 40 px from (40, 40): raw E 0.2 but 0.9 at (2, 4) and NaN at (0, 0); smoothed
// E 0.3 but 0.7 at (3, 2) and NaN at (0, 0).
sessions::GraspFunction grid() {
  sessions::GraspFunction f;
  f.step = 40;
  f.origin = {40, 40};
  f.raw = cv::Mat(5, 7, CV_64FC1, cv::Scalar(0.2));
  f.smoothed = cv::Mat(5, 7, CV_64FC1, cv::Scalar(0.3));
  f.raw.at<double>(2, 4) = 0.9;
  f.smoothed.at<double>(3, 2) = 0.7;
  f.raw.at<double>(0, 0) = f.smoothed.at<double>(0, 0) = kNaN;
  f.on_object = cv::Mat(5, 7, CV_8UC1, cv::Scalar(1));
  f.angle = cv::Mat(5, 7, CV_64FC1, cv::Scalar(0));
  f.grasp_depth = 0.69;
  f.sigma_px = 0.005 * 525 / 0.69;
  f.grasps_scored = 35 * 8;
  f.raw_peak = f.cell_center(2, 4);
  f.raw_peak_value = 0.9;
  f.smoothed_peak = f.cell_center(3, 2);
  f.smoothed_peak_value = 0.7;
  return f;
}

Rgb pixel_at(const PngImage& png, const GraspFunctionFigureLayout& l, std::size_t panel,
             const Eigen::Vector2d& p, double dpi) {
  const Eigen::Vector2d at = l.to_canvas(panel, p) * dpi / kPointsPerInch;
  return png.at(static_cast<int>(at.x()), static_cast<int>(at.y()));
}

// The image pixel that PNG pixel (px, py) shows in panel p: the pixels are painted nearest.
cv::Point image_pixel(const GraspFunctionFigureLayout& l, std::size_t panel, int px, int py,
                      double dpi) {
  const double x = (px + 0.5) * kPointsPerInch / dpi, y = (py + 0.5) * kPointsPerInch / dpi;
  return {l.crop.x + static_cast<int>(std::floor((x - l.panels[panel].x) / l.scale)),
          l.crop.y + static_cast<int>(std::floor((y - l.panels[panel].y) / l.scale))};
}

TEST(GraspFunctionFigure, EveryPixelIsTheDocumentedMixOfHeatAndDepthShade) {
  testing::ScratchDir dir;
  const cv::Mat depth = scene();
  const sessions::GraspFunction f = grid();
  const GraspFunctionFigureOptions o;
  write_grasp_function_figure(depth, f, render::primesense_intrinsics(), o, dir / "gf.png");
  const PngImage png = read_png_image(dir / "gf.png");
  const GraspFunctionFigureLayout l = grasp_function_figure_layout(depth, f, o);
  const Colormap viridis = Colormap::named("viridis"), gray = Colormap::named("gray_r");
  // Over the ramp, away from its outline and the peaks' markers: each PNG pixel is the mix of
  // its cell's heat and the shade of the image pixel under it, gray_r over the crop's returns
  // (0.60 to 0.70 m).
  int checked = 0;
  for (std::size_t panel : {0u, 1u}) {
    const cv::Mat& grid = panel == 0 ? f.raw : f.smoothed;
    for (int y = 95; y < 126; y += 6)
      for (int x = 75; x < 190; x += 5) {
        const Eigen::Vector2d at = l.to_canvas(panel, Eigen::Vector2d(x, y)) * o.dpi / 72;
        const int px = static_cast<int>(at.x()), py = static_cast<int>(at.y());
        const cv::Point image = image_pixel(l, panel, px, py, o.dpi);
        const double d = depth.at<float>(image.y, image.x);
        const int row = static_cast<int>(std::floor((image.y - 40) / 40.0 + 0.5));
        const int col = static_cast<int>(std::floor((image.x - 40) / 40.0 + 0.5));
        const Eigen::Vector2d center = f.cell_center(row, col);
        if ((Eigen::Vector2d(image.x, image.y) - f.raw_peak).norm() < 20 ||
            (Eigen::Vector2d(image.x, image.y) - f.smoothed_peak).norm() < 25)
          continue;  // under a marker
        ASSERT_NEAR(center.x(), image.x, 20);
        const Rgb expected =
            blend(viridis.at(grid.at<double>(row, col)), gray.at((d - 0.60) / (0.70 - 0.60)));
        EXPECT_LE(distance(png.at(px, py), expected), 3)
            << "panel " << panel << " image pixel " << image.x << ", " << image.y;
        ++checked;
      }
  }
  EXPECT_GT(checked, 100);
}

TEST(GraspFunctionFigure, CellsBlendTheirQualitysColourWithTheDepthShade) {
  testing::ScratchDir dir;
  const cv::Mat depth = scene();
  const sessions::GraspFunction f = grid();
  const GraspFunctionFigureOptions o;
  write_grasp_function_figure(depth, f, render::primesense_intrinsics(), o, dir / "gf.png");
  const PngImage png = read_png_image(dir / "gf.png");
  const GraspFunctionFigureLayout l = grasp_function_figure_layout(depth, f, o);
  EXPECT_EQ(png.width, static_cast<int>(std::lround(o.width_in * o.dpi)));
  EXPECT_EQ(png.height, static_cast<int>(std::lround(l.height_pt / kPointsPerInch * o.dpi)));
  // Both panels show the same crop (here the whole image: the cells reach its border) side by
  // side at one scale.
  EXPECT_EQ(l.crop, cv::Rect(0, 0, 320, 240));
  EXPECT_DOUBLE_EQ(l.panels[0].y, l.panels[1].y);
  EXPECT_DOUBLE_EQ(l.panels[0].width, l.panels[1].width);
  EXPECT_GT(l.panels[1].x, l.panels[0].x + l.panels[0].width);

  const Colormap viridis = Colormap::named("viridis");
  const Rgb table{0, 0, 0};  // the far end of gray_r
  // 17 px right of a cell's centre: inside the 40 px cell, clear of the peak markers.
  const Eigen::Vector2d aside(17, 0);
  const Eigen::Vector2d raw_peak = f.cell_center(2, 4), smoothed_peak = f.cell_center(3, 2);
  EXPECT_LE(distance(pixel_at(png, l, 0, raw_peak + aside, o.dpi), blend(viridis.at(0.9), table)),
            4);
  EXPECT_LE(distance(pixel_at(png, l, 1, raw_peak + aside, o.dpi), blend(viridis.at(0.3), table)),
            4);
  EXPECT_LE(
      distance(pixel_at(png, l, 1, smoothed_peak + aside, o.dpi), blend(viridis.at(0.7), table)),
      4);
  EXPECT_LE(
      distance(pixel_at(png, l, 0, smoothed_peak + aside, o.dpi), blend(viridis.at(0.2), table)),
      4);
  // Over the box (near: white in gray_r) the same E blends over white.
  const Eigen::Vector2d on_box = f.cell_center(4, 6);
  EXPECT_LE(distance(pixel_at(png, l, 0, on_box, o.dpi), blend(viridis.at(0.2), {255, 255, 255})),
            4);
  // A NaN cell leaves the depth as it is: the table, and the no-return patch in its own colour.
  EXPECT_LE(distance(pixel_at(png, l, 0, f.cell_center(0, 0) + aside, o.dpi), table), 3);
  EXPECT_LE(distance(pixel_at(png, l, 1, {30, 30}, o.dpi), kNoReturnColor), 3);
  // The box is outlined in white, on both sides of its edge, in both panels.
  for (std::size_t panel : {0u, 1u}) {
    EXPECT_LE(distance(pixel_at(png, l, panel, {249.5, 200}, o.dpi), {255, 255, 255}), 3);
    EXPECT_LE(distance(pixel_at(png, l, panel, {280, 169.5}, o.dpi), {255, 255, 255}), 3);
  }
  // The raw peak's cross meets at its centre, the smoothed peak's circle passes 6 pt right of
  // its centre; both in both panels.
  for (std::size_t panel : {0u, 1u}) {
    EXPECT_LE(distance(pixel_at(png, l, panel, raw_peak, o.dpi), kRed), 12) << panel;
    const Eigen::Vector2d on_circle = smoothed_peak + Eigen::Vector2d(6.0 / l.scale, 0);
    EXPECT_LE(distance(pixel_at(png, l, panel, on_circle, o.dpi), kRed), 20) << panel;
  }
}

TEST(GraspFunctionFigure, SameInputGivesSameBytesAndSvgAndPdfRenderBack) {
  testing::ScratchDir dir;
  const cv::Mat depth = scene();
  const sessions::GraspFunction f = grid();
  GraspFunctionFigureOptions o;
  o.dpi = 100;
  o.include_off_object = false;
  for (const std::string ext : {".png", ".svg", ".pdf"}) {
    write_grasp_function_figure(depth, f, render::primesense_intrinsics(), o, dir / ("a" + ext));
    write_grasp_function_figure(depth, f, render::primesense_intrinsics(), o, dir / ("b" + ext));
    EXPECT_EQ(read_file(dir / ("a" + ext)), read_file(dir / ("b" + ext))) << ext;
  }
  const testing::CommandResult svg =
      testing::run_command("rsvg-convert -d 100 -p 100 -f png -o " +
                           testing::quoted(dir / "svg.png") + " " + testing::quoted(dir / "a.svg"));
  ASSERT_EQ(svg.exit_code, 0) << svg.err;
  const testing::CommandResult pdf =
      testing::run_command("pdftoppm -png -r 100 -singlefile " + testing::quoted(dir / "a.pdf") +
                           " " + testing::quoted(dir / "pdf"));
  ASSERT_EQ(pdf.exit_code, 0) << pdf.err;
  // Both render back to the PNG's size with the cells' colours where the PNG has them, the
  // peak cell and the last (the cells are one image, which must show whole), in (A): (B) holds
  // the scale bar in that corner.
  const GraspFunctionFigureLayout l = grasp_function_figure_layout(depth, f, o);
  const PngImage png = read_png_image(dir / "a.png");
  const Colormap viridis = Colormap::named("viridis");
  const Eigen::Vector2d aside(17, 0);
  for (const char* name : {"svg.png", "pdf.png"}) {
    const PngImage back = read_png_image(dir / name);
    EXPECT_NEAR(back.width, png.width, 1) << name;
    EXPECT_NEAR(back.height, png.height, 1) << name;
    EXPECT_LE(distance(pixel_at(back, l, 0, f.cell_center(2, 4) + aside, o.dpi),
                       blend(viridis.at(0.9), {0, 0, 0})),
              12)
        << name;
    EXPECT_LE(distance(pixel_at(back, l, 0, f.cell_center(4, 6), o.dpi),
                       blend(viridis.at(0.2), {255, 255, 255})),
              12)
        << name;
  }
}

TEST(GraspFunctionFigure, BadInputNamesTheFile) {
  testing::ScratchDir dir;
  const cv::Mat depth = scene();
  const sessions::GraspFunction f = grid();
  const render::CameraIntrinsics k = render::primesense_intrinsics();
  testing::expect_file_error([&] { write_grasp_function_figure(depth, f, k, {}, dir / "gf.jpg"); },
                             dir / "gf.jpg", "unknown figure format \".jpg\"");
  EXPECT_FALSE(std::filesystem::exists(dir / "gf.jpg"));
  testing::expect_file_error([&] { write_grasp_function_figure(depth, f, k, {}, dir / "gf"); },
                             dir / "gf", "no file extension");
  sessions::GraspFunction wrong = f;
  wrong.smoothed = cv::Mat(4, 7, CV_64FC1, cv::Scalar(0.1));
  testing::expect_file_error(
      [&] { write_grasp_function_figure(depth, wrong, k, {}, dir / "size.png"); }, dir / "size.png",
      "smoothed grid must be 5 x 7 float64");
  wrong = f;
  f.raw.convertTo(wrong.raw, CV_32F);
  testing::expect_file_error(
      [&] { write_grasp_function_figure(depth, wrong, k, {}, dir / "type.png"); }, dir / "type.png",
      "raw grid must be float64");
  cv::Mat wide;
  depth.convertTo(wide, CV_64F);
  testing::expect_file_error(
      [&] { write_grasp_function_figure(wide, f, k, {}, dir / "depth.png"); }, dir / "depth.png",
      "float32");
  GraspFunctionFigureOptions bad;
  bad.width_in = 0;
  testing::expect_file_error(
      [&] { write_grasp_function_figure(depth, f, k, bad, dir / "bad.png"); }, dir / "bad.png",
      "width_in must be a positive number of inches, got 0");
  bad = {};
  bad.columns = 3;
  testing::expect_file_error(
      [&] { write_grasp_function_figure(depth, f, k, bad, dir / "bad.png"); }, dir / "bad.png",
      "columns must be 1 or 2, got 3");
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.png"));
}

}  // namespace
}  // namespace graspscope::overlays
