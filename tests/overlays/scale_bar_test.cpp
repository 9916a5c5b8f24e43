// The scale bar: a round length (1, 2, 5 x 10^n m) near a fifth of the panel's width, fx * L / Z
// image pixels long at Z the median depth of the returns in the crop, drawn dark in the panel's
// bottom-right corner where the pixels show it that long; nothing without returns.
#include "scale_bar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "graspscope/overlays/canvas.hpp"
#include "test_support.hpp"

namespace graspscope::overlays {
namespace {

const render::CameraIntrinsics kCamera = render::primesense_intrinsics();  // fx = 525

// The longest run of dark pixels in row y: {first x, length}.
std::pair<int, int> dark_run(const PngImage& image, int y) {
  std::pair<int, int> best{0, 0};
  for (int x = 0, start = 0; x <= image.width; ++x) {
    const bool dark = x < image.width && image.at(x, y).r < 100;
    if (!dark) {
      if (x - start > best.second) best = {start, x - start};
      start = x + 1;
    }
  }
  return best;
}

TEST(ScaleBar, MedianDepthIsOfTheReturnsInTheCrop) {
  cv::Mat depth(10, 10, CV_32FC1, cv::Scalar(0.7));
  depth(cv::Rect(0, 0, 10, 4)) = 2.0;  // 40%: the mean would be 1.22 m, the median stays
  depth(cv::Rect(0, 9, 10, 1)) = 0.0f;
  depth.at<float>(8, 0) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_DOUBLE_EQ(*median_return_depth(depth, {0, 0, 10, 10}), 0.7f);
  EXPECT_DOUBLE_EQ(*median_return_depth(depth, {0, 0, 10, 4}), 2.0f);
  // An even count: halfway between the middle two.
  EXPECT_NEAR(*median_return_depth(depth, {0, 3, 1, 2}), (2.0 + 0.7) / 2, 1e-6);
  EXPECT_FALSE(median_return_depth(depth, {0, 9, 10, 1}));
  EXPECT_FALSE(median_return_depth(cv::Mat(4, 4, CV_32FC1, cv::Scalar(0)), {0, 0, 4, 4}));
}

TEST(ScaleBar, LengthIsRoundAndNearAFifthOfThePanel) {
  // 750 points a metre (525 px at 0.7 m): a fifth of 80 pt is 2.1 cm.
  ScaleBar bar = round_scale_bar(750, 80);
  EXPECT_DOUBLE_EQ(bar.metres, 0.02);
  EXPECT_EQ(bar.label, "2 cm");
  EXPECT_DOUBLE_EQ(bar.bar.width, 15);
  EXPECT_EQ(round_scale_bar(750, 200).label, "5 cm");   // 5.3 cm wanted
  EXPECT_EQ(round_scale_bar(750, 100).label, "2 cm");   // 2.7: nearer 2 than 5 on a log scale
  EXPECT_EQ(round_scale_bar(750, 40).label, "1 cm");    // 1.07
  EXPECT_EQ(round_scale_bar(7500, 40).label, "1 mm");   // 1.07 mm
  EXPECT_EQ(round_scale_bar(7500, 100).label, "2 mm");  // 2.7 mm
  EXPECT_EQ(round_scale_bar(75, 100).label, "20 cm");
  EXPECT_EQ(round_scale_bar(75, 400).label, "1 m");
  for (const double ppm : {3.0, 75.0, 750.0, 7500.0, 1e5})
    for (const double width : {50.0, 160.0, 500.0}) {
      const ScaleBar b = round_scale_bar(ppm, width);
      const double mantissa = b.metres / std::pow(10.0, std::floor(std::log10(b.metres) + 1e-9));
      EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
                  std::abs(mantissa - 5) < 1e-9)
          << b.metres;
      // 1-2-5 steps are at most 2.5 apart: the nearest is within sqrt(2.5) of a fifth.
      EXPECT_GE(b.bar.width, 0.2 * width / std::sqrt(2.5) - 1e-9) << ppm << " " << width;
      EXPECT_LE(b.bar.width, 0.2 * width * std::sqrt(2.5) + 1e-9) << ppm << " " << width;
    }
}

TEST(ScaleBar, IsAsLongAsTheCameraSaysInTheBottomRightCorner) {
  testing::ScratchDir dir;
  // A flat table at 0.7 m but for a strip of 2 m (less than half the crop: the median stays).
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(0.7));
  depth(cv::Rect(100, 50, 80, 20)) = 2.0;
  const cv::Rect crop(100, 50, 80, 60);
  for (const double dpi : {72.0, 144.0, 150.0}) {
    const std::filesystem::path png =
        dir / ("bar" + std::to_string(static_cast<int>(dpi)) + ".png");
    Canvas canvas(png, 100.0 / 72, 80.0 / 72, dpi);  // 1, 2 or 2.08 px a point
    const Rect panel{10, 10, 80, 60};                // the crop at 1 pt a pixel
    const std::optional<ScaleBar> bar = draw_scale_bar(canvas, panel, depth, crop, 1.0, kCamera);
    ASSERT_TRUE(bar);
    EXPECT_EQ(bar->label, "2 cm");
    // 525 px * 0.02 m / 0.7 m = 15 image pixels, 15 points at this scale.
    // snapped to whole pixels: 31 of them at 150 dpi.
    EXPECT_NEAR(bar->bar.width, std::round(15 * dpi / 72) * 72 / dpi, 1e-9);
    canvas.save();
    const PngImage image = read_png_image(png);
    const double px = dpi / 72;
    const int row = static_cast<int>((bar->bar.y + bar->bar.height / 2) * px);
    const auto [x, length] = dark_run(image, row);
    EXPECT_EQ(length, static_cast<int>(std::lround(15 * px))) << dpi;
    EXPECT_NEAR(x, bar->bar.x * px, 0.5) << dpi;
    // In the bottom-right corner, clear of the panel's edges.
    const double right = (panel.x + panel.width) * px, bottom = (panel.y + panel.height) * px;
    EXPECT_LT(x + length, right - 2 * px) << dpi;
    EXPECT_GT(x + length, right - 15 * px) << dpi;
    EXPECT_LT(row, bottom - 2 * px) << dpi;
    EXPECT_GT(row, bottom - 12 * px) << dpi;
    EXPECT_GT(x, (panel.x + panel.width / 2) * px) << dpi;
    // Its label above it: dark pixels in the rows between the bar and the panel's middle.
    int label_ink = 0;
    for (int y = static_cast<int>((panel.y + panel.height / 2) * px); y < row - 2 * px; ++y)
      for (int xx = x; xx < x + length; ++xx) label_ink += image.at(xx, y).r < 160;
    EXPECT_GT(label_ink, 8 * px * px) << dpi;
  }
  // Twice as far, half as long: 5 cm is then nearest a fifth (18.75 px).
  Canvas canvas(dir / "far.png", 100.0 / 72, 80.0 / 72, 72);
  const cv::Mat far(240, 320, CV_32FC1, cv::Scalar(1.4));
  const std::optional<ScaleBar> bar =
      draw_scale_bar(canvas, {10, 10, 80, 60}, far, crop, 1.0, kCamera);
  ASSERT_TRUE(bar);
  EXPECT_EQ(bar->label, "5 cm");
  EXPECT_NEAR(bar->bar.width, 18.75, 0.5);  // snapped to whole pixels
  // At twice the scale (points per image pixel), twice as long on the canvas.
  Canvas twice(dir / "twice.png", 200.0 / 72, 160.0 / 72, 72);
  const std::optional<ScaleBar> zoomed =
      draw_scale_bar(twice, {10, 10, 160, 120}, depth, crop, 2.0, kCamera);
  ASSERT_TRUE(zoomed);
  EXPECT_EQ(zoomed->label, "2 cm");
  EXPECT_NEAR(zoomed->bar.width, 30, 1e-9);
}

TEST(ScaleBar, NothingWithoutReturnsOrRoom) {
  testing::ScratchDir dir;
  Canvas canvas(dir / "none.png", 1, 1, 72);
  const cv::Mat none(100, 100, CV_32FC1, cv::Scalar(0));
  EXPECT_FALSE(draw_scale_bar(canvas, {0, 0, 60, 60}, none, {0, 0, 60, 60}, 1.0, kCamera));
  const cv::Mat flat(100, 100, CV_32FC1, cv::Scalar(0.7));
  EXPECT_FALSE(draw_scale_bar(canvas, {0, 0, 20, 12}, flat, {0, 0, 20, 12}, 1.0, kCamera));
}

}  // namespace
}  // namespace graspscope::overlays
