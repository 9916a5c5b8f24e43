// The crop montage (thesis Figures 3.2, 5.2): crops in a grid of `columns`, all in gray_r over
// one range with whole, sharp pixels (in PNG, and in SVG and PDF rendered back at another
// resolution), a colour bar of that range, the jaws where they are given, no returns in their
// colour, empty crops left blank, multi-line captions that wrap rather than shrink; the same
// input gives the same bytes in every format; bad options name the file.
#include "graspscope/overlays/crop_montage.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <string>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/sessions/grasp_crop.hpp"
#include "test_support.hpp"

namespace graspscope::overlays {
namespace {

constexpr Rgb kWhite{255, 255, 255}, kBlack{0, 0, 0};

int distance(Rgb a, Rgb b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
}

// Near (0.6 m, white in gray_r) where (r + c) is even, far (0.7 m, black) where odd: every
// pixel differs from its neighbours, as blurring would show.
cv::Mat checkerboard() {
  cv::Mat crop(32, 32, CV_32FC1);
  for (int r = 0; r < 32; ++r)
    for (int c = 0; c < 32; ++c) crop.at<float>(r, c) = (r + c) % 2 == 0 ? 0.6f : 0.7f;
  return crop;
}

// The colour `png` (at dpi) shows at crop pixel (c, r) + offset (crop pixels) of cell.
Rgb crop_pixel(const PngImage& png, const Rect& cell, double c, double r, double dpi) {
  const double px = dpi / kPointsPerInch, per = cell.width / 32;
  return png.at(static_cast<int>((cell.x + (c + 0.5) * per) * px),
                static_cast<int>((cell.y + (r + 0.5) * per) * px));
}

// Every pixel of the checkerboard but the outermost (under the frame), at its centre and 0.3 of
// a pixel towards each side, shows its own colour: the pixels stay whole at any resolution.
void expect_sharp(const PngImage& png, const Rect& cell, double dpi, const char* what) {
  int wrong = 0;
  for (int r = 1; r < 31; ++r)
    for (int c = 1; c < 31; ++c)
      for (const auto& [dx, dy] : {std::pair{0.0, 0.0}, std::pair{-0.3, 0.0}, std::pair{0.3, 0.0},
                                   std::pair{0.0, -0.3}, std::pair{0.0, 0.3}})
        wrong += distance(crop_pixel(png, cell, c + dx, r + dy, dpi),
                          (r + c) % 2 == 0 ? kWhite : kBlack) > 12;
  EXPECT_EQ(wrong, 0) << what;
}

TEST(CropMontage, CropsAreGrayROverOneRangeWithWholePixels) {
  testing::ScratchDir dir;
  cv::Mat halves(32, 32, CV_32FC1, cv::Scalar(0.6));
  halves(cv::Rect(16, 0, 16, 32)) = 0.65;  // halfway between the checkerboard's 0.6 and 0.7
  halves(cv::Rect(0, 0, 4, 4)) = 0.0f;     // no return
  const std::vector<cv::Mat> crops{checkerboard(), cv::Mat(), halves};
  const std::vector<std::string> captions{"#1 class 2", "", "#3"};
  CropMontageOptions o;
  o.columns = 2;
  write_crop_montage(crops, captions, "test crops", o, dir / "m.png");
  const PngImage png = read_png_image(dir / "m.png");
  const CropMontageLayout l = crop_montage_layout(crops, captions, "test crops", o);
  EXPECT_EQ(png.width, static_cast<int>(std::lround(l.width_pt / kPointsPerInch * o.dpi)));
  EXPECT_EQ(png.height, static_cast<int>(std::lround(l.height_pt / kPointsPerInch * o.dpi)));
  ASSERT_EQ(l.cells.size(), 3u);
  // Two a row: the third below the first.
  EXPECT_DOUBLE_EQ(l.cells[1].y, l.cells[0].y);
  EXPECT_GT(l.cells[1].x, l.cells[0].x + l.cells[0].width);
  EXPECT_DOUBLE_EQ(l.cells[2].x, l.cells[0].x);
  EXPECT_GT(l.cells[2].y, l.cells[0].y + l.cells[0].height);
  // 128 px a cell at 150 dpi: 4 a crop pixel.
  EXPECT_NEAR(l.cells[0].width * o.dpi / kPointsPerInch, 128, 1e-9);
  expect_sharp(png, l.cells[0], o.dpi, "png");
  // The empty crop's cell is blank.
  EXPECT_EQ(distance(crop_pixel(png, l.cells[1], 16, 16, o.dpi), kWhite), 0);
  EXPECT_EQ(distance(crop_pixel(png, l.cells[2], 8, 16, o.dpi), kWhite), 0);
  const Rgb middle = Colormap::named("gray_r").at(0.5);
  EXPECT_LE(distance(crop_pixel(png, l.cells[2], 24, 16, o.dpi), middle), 3);
  EXPECT_EQ(distance(crop_pixel(png, l.cells[2], 2, 2, o.dpi), kNoReturnColor), 0);
  // The depth scale: the range of all the crops' returns, white (near) at the bottom of the bar.
  EXPECT_DOUBLE_EQ(l.depth_lo, 0.6f);
  EXPECT_DOUBLE_EQ(l.depth_hi, 0.7f);
  EXPECT_GT(l.colorbar.x, l.cells[1].x + l.cells[1].width);
  const double px = o.dpi / kPointsPerInch;
  const auto bar_at = [&](double share) {  // from the bottom
    return png.at(static_cast<int>((l.colorbar.x + l.colorbar.width / 2) * px),
                  static_cast<int>((l.colorbar.y + l.colorbar.height * (1 - share)) * px));
  };
  const Colormap gray_r = Colormap::named("gray_r");
  EXPECT_LE(distance(bar_at(0.02), gray_r.at(0.02)), 6);
  EXPECT_LE(distance(bar_at(0.98), gray_r.at(0.98)), 6);
}

TEST(CropMontage, JawsAreDrawnWhereTheGraspPutsThem) {
  testing::ScratchDir dir;
  // A grasp 38 px wide in the image: 38 / 3 crop pixels (96 px brought to 32) either side of the
  // crop's centre (15.5, 15.5), along x.
  const double half = 38.0 / 3 / 2;
  const std::vector<cv::Mat> crops{cv::Mat(32, 32, CV_32FC1, cv::Scalar(0.7))};
  CropMontageOptions o;
  o.jaws = {{Eigen::Vector2d(15.5 - half, 15.5), Eigen::Vector2d(15.5 + half, 15.5)}};
  write_crop_montage(crops, {"#1"}, "jaws", o, dir / "m.png");
  const PngImage png = read_png_image(dir / "m.png");
  const Rect cell = crop_montage_layout(crops, {"#1"}, "jaws", o).cells[0];
  const Rgb orange{255, 127, 14};
  for (const double x : {15.5 - half, 15.5 + half}) {
    EXPECT_LE(distance(crop_pixel(png, cell, x, 15.5, o.dpi), orange), 30) << x;
    // The bar across the jaw: 0.1 of the cell either way.
    EXPECT_LE(distance(crop_pixel(png, cell, x, 15.5 - 2.5, o.dpi), orange), 30) << x;
  }
  EXPECT_LE(distance(crop_pixel(png, cell, 15.5, 15.5, o.dpi), orange), 30);  // the axis
  // Beyond the jaws, and off the axis, the crop: white (one depth: the range's near end).
  EXPECT_EQ(distance(crop_pixel(png, cell, 15.5 + half + 3, 15.5, o.dpi), kWhite), 0);
  EXPECT_EQ(distance(crop_pixel(png, cell, 15.5, 10, o.dpi), kWhite), 0);
}

// A grasp's jaw tips taken into its crop, as the session's montage takes them: on the crop's x
// axis through its centre, half the opening in crop pixels (width_px / 3 / 2) either side,
// whatever the grasp's angle; and drawn there.
TEST(CropMontage, AGraspsJawsLandWhereItsOpeningPutsThem) {
  testing::ScratchDir dir;
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.7));
  const render::CameraIntrinsics k = render::primesense_intrinsics();
  sessions::Grasp2D g;
  g.center = {300, 220};
  g.angle = 0.7;
  g.depth = 0.68;
  g.width = 0.05;
  const sessions::GraspCrop crop = sessions::crop_grasp(depth, g);
  const auto tips = g.endpoints(k);
  const std::array<Eigen::Vector2d, 2> jaws{crop.transform.to_crop(tips[0]),
                                            crop.transform.to_crop(tips[1])};
  const double half = g.width_px(k) / 3 / 2;
  EXPECT_NEAR(jaws[0].x(), 15.5 - half, 1e-9);
  EXPECT_NEAR(jaws[1].x(), 15.5 + half, 1e-9);
  EXPECT_NEAR(jaws[0].y(), 15.5, 1e-9);
  EXPECT_NEAR(jaws[1].y(), 15.5, 1e-9);
  CropMontageOptions o;
  o.jaws = {jaws};
  write_crop_montage({crop.depth}, {"#7"}, "jaws", o, dir / "m.png");
  const PngImage png = read_png_image(dir / "m.png");
  const Rect cell = crop_montage_layout({crop.depth}, {"#7"}, "jaws", o).cells[0];
  for (const double x : {15.5 - half, 15.5 + half})
    EXPECT_LE(distance(crop_pixel(png, cell, x, 15.5 - 2.5, o.dpi), {255, 127, 14}), 30) << x;
}

TEST(CropMontage, CaptionLinesAndTheTitleSizeTheFigure) {
  const std::vector<cv::Mat> crops(3, checkerboard());
  CropMontageOptions o;
  const CropMontageLayout one = crop_montage_layout(crops, {"a", "b", "c"}, "t", o);
  const CropMontageLayout two = crop_montage_layout(crops, {"a\nb", "b", "c"}, "t", o);
  EXPECT_NEAR(two.height_pt - one.height_pt, 10, 1e-9);  // a caption line
  // The grid, then the colour bar 10 pt beyond it, 10 pt wide, its labels and a margin.
  EXPECT_NEAR(one.colorbar.x, 8 + 3 * 128.0 / 150 * 72 + 2 * 6 + 10, 1e-9);
  EXPECT_GT(one.width_pt, one.colorbar.x + 10 + 30 + 8);
  // At font_pt 12, the captions are 12 pt: a line is 15 pt; a caption too long for its cell
  // wraps at its spaces (a line more) rather than shrinking.
  o.font_pt = 12;
  const CropMontageLayout big = crop_montage_layout(crops, {"a", "b", "c"}, "t", o);
  const CropMontageLayout wraps = crop_montage_layout(crops, {"aaaaa bbbbb", "b", "c"}, "t", o);
  EXPECT_NEAR(wraps.height_pt - big.height_pt, 15, 1e-9);
  o.font_pt = 0;
  const CropMontageLayout wide =
      crop_montage_layout(crops, {"a", "b", "c"}, std::string(120, 'm'), o);
  EXPECT_GT(wide.width_pt, one.width_pt + 500);  // the title fits
  o.columns = 1;
  o.cell_in = 1;
  const CropMontageLayout column = crop_montage_layout(crops, {"a", "b", "c"}, "t", o);
  EXPECT_DOUBLE_EQ(column.cells[2].x, column.cells[0].x);
  EXPECT_DOUBLE_EQ(column.cells[0].width, 72);
}

TEST(CropMontage, SameInputGivesSameBytesAndSvgAndPdfStaySharp) {
  testing::ScratchDir dir;
  const std::vector<cv::Mat> crops{checkerboard(), checkerboard()};
  const std::vector<std::string> captions{"#1: class 2\nE = 0.50", "#2"};
  const CropMontageOptions o;
  for (const std::string ext : {".png", ".svg", ".pdf"}) {
    write_crop_montage(crops, captions, "crops", o, dir / ("a" + ext));
    write_crop_montage(crops, captions, "crops", o, dir / ("b" + ext));
    EXPECT_EQ(read_file(dir / ("a" + ext)), read_file(dir / ("b" + ext))) << ext;
  }
  const CropMontageLayout l = crop_montage_layout(crops, captions, "crops", o);
  // At 300 dpi a crop pixel is 8 px: a viewer's smoothing of a 32 px image would mix its
  // neighbours 0.3 of a pixel from its centre.
  for (const std::string format : {"svg", "pdf"}) {
    const std::filesystem::path png = dir / (format + ".png");
    const testing::CommandResult back = testing::render_back(dir / ("a." + format), png, 300);
    if (back.exit_code == 127) continue;  // the tool is not installed
    ASSERT_EQ(back.exit_code, 0) << back.err;
    expect_sharp(read_png_image(png), l.cells[1], 300, format.c_str());
  }
}

TEST(CropMontage, BadOptionsNameTheFile) {
  testing::ScratchDir dir;
  const std::vector<cv::Mat> crops{checkerboard()};
  CropMontageOptions o;
  o.columns = 0;
  testing::expect_file_error([&] { write_crop_montage(crops, {"a"}, "t", o, dir / "m.png"); },
                             dir / "m.png", "columns must be a positive number, got 0");
  o.columns = 8;
  o.cell_in = -1;
  testing::expect_file_error([&] { write_crop_montage(crops, {"a"}, "t", o, dir / "m.png"); },
                             dir / "m.png", "cell_in must be a positive number");
  testing::expect_file_error([&] { write_crop_montage(crops, {"a"}, "t", {}, dir / "m.tiff"); },
                             dir / "m.tiff", "unknown figure format");
  o.cell_in = 1;
  o.jaws = {{Eigen::Vector2d(1, 1), Eigen::Vector2d(2, 1)},
            {Eigen::Vector2d(1, 1), Eigen::Vector2d(2, 1)}};
  testing::expect_file_error([&] { write_crop_montage(crops, {"a"}, "t", o, dir / "m.png"); },
                             dir / "m.png",
                             "one pair of jaws per crop is needed: 2 pairs for 1 crops");
  EXPECT_FALSE(std::filesystem::exists(dir / "m.png"));
}

}  // namespace
}  // namespace graspscope::overlays
