// The sampling figure (thesis Figure 5.1): three panels of one crop at one scale, the edge map
// white on black, free grasps green and colliding ones red over the faded depth, a scale bar of
// the camera's length in (C); the same input gives the same bytes in PNG, SVG and PDF, which
// render back; bad input names the file.
#include "graspscope/overlays/sampling_figure.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "scale_bar.hpp"
#include "test_support.hpp"

namespace graspscope::overlays {
namespace {

const render::CameraIntrinsics kCamera = render::primesense_intrinsics();  // fx = 525
const sessions::Gripper kGripper;
constexpr Rgb kGreen{44, 160, 44}, kRed{214, 39, 40};

int distance(Rgb a, Rgb b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
}

// A table at 0.7 m with a 60 x 60 px box at 0.66 m from (130, 90).
cv::Mat scene() {
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(0.7));
  depth(cv::Rect(130, 90, 60, 60)) = 0.66;
  return depth;
}

// The box's outline every 2 px with outward normals, and two grasps across it: a horizontal
// one at y = 105 and a vertical one at x = 175.
sessions::AntipodalSample sample() {
  sessions::AntipodalSample s;
  for (int t = 130; t < 190; t += 2) {
    s.edges.push_back({{t, 90}, {0, -1}});
    s.edges.push_back({{t, 148}, {0, 1}});
    s.edges.push_back({{130, t - 40}, {-1, 0}});
    s.edges.push_back({{188, t - 40}, {1, 0}});
  }
  s.diagnostics.edge_pixels = s.edges.size();
  sessions::Grasp2D across;
  across.center = {160, 105};
  across.depth = 0.68;
  across.width = 0.1;  // 77 px at 0.68 m: past both sides
  sessions::Grasp2D down = across;
  down.center = {175, 120};
  down.angle = std::numbers::pi / 2;
  s.grasps = {across, down};
  return s;
}

Rgb pixel_at(const PngImage& png, const SamplingFigureLayout& l, std::size_t panel,
             const Eigen::Vector2d& p, double dpi) {
  const Eigen::Vector2d at = l.to_canvas(panel, p) * dpi / kPointsPerInch;
  return png.at(static_cast<int>(at.x()), static_cast<int>(at.y()));
}

// The least distance to c of the 3 x 3 pixels about image pixel p: a thin line's colour, wherever
// it falls between pixels.
int nearest(const PngImage& png, const SamplingFigureLayout& l, std::size_t panel,
            const Eigen::Vector2d& p, double dpi, Rgb c) {
  const Eigen::Vector2d at = l.to_canvas(panel, p) * dpi / kPointsPerInch;
  int best = 765;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      best = std::min(
          best, distance(png.at(static_cast<int>(at.x()) + dx, static_cast<int>(at.y()) + dy), c));
  return best;
}

TEST(SamplingFigure, PanelsShowTheEdgesNormalsAndGraspsOfOneCrop) {
  testing::ScratchDir dir;
  const cv::Mat depth = scene();
  const sessions::AntipodalSample s = sample();
  const SamplingFigureOptions o;
  const std::vector<bool> collides{false, true};
  write_sampling_figure(depth, s, collides, kCamera, kGripper, o, dir / "s.png");
  const PngImage png = read_png_image(dir / "s.png");
  const SamplingFigureLayout l = sampling_figure_layout(depth, s, collides, o);
  EXPECT_EQ(png.width, static_cast<int>(std::lround(o.width_in * o.dpi)));
  EXPECT_EQ(png.height, static_cast<int>(std::lround(l.height_pt / kPointsPerInch * o.dpi)));
  // The edges' box (130..188 x 90..148) with 25 px around it is 108 px: widened to 120 about its
  // centre (159, 119).
  EXPECT_NEAR(l.crop.x, 100, 1);
  EXPECT_NEAR(l.crop.y, 60, 1);
  EXPECT_EQ(l.crop.width, 120);
  EXPECT_EQ(l.crop.height, 120);
  for (std::size_t i = 1; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(l.panels[i].y, l.panels[0].y);
    EXPECT_DOUBLE_EQ(l.panels[i].width, l.panels[0].width);
    EXPECT_GT(l.panels[i].x, l.panels[i - 1].x + l.panels[i - 1].width);
  }
  EXPECT_NEAR(l.scale * l.crop.width, l.panels[0].width, 1e-9);

  // (A): white edges on black.
  EXPECT_LE(distance(pixel_at(png, l, 0, {160, 90}, o.dpi), {255, 255, 255}), 12);
  EXPECT_LE(distance(pixel_at(png, l, 0, {160, 120}, o.dpi), {0, 0, 0}), 12);
  // (C): the free grasp green, the colliding one red, over the faded depth.
  EXPECT_LE(nearest(png, l, 2, {145, 105}, o.dpi, kGreen), 30);
  EXPECT_LE(nearest(png, l, 2, {175, 135}, o.dpi, kRed), 30);
  EXPECT_GT(nearest(png, l, 2, {145, 105}, o.dpi, kRed), 200);
  EXPECT_GT(pixel_at(png, l, 2, {115, 75}, o.dpi).r, 100);  // the far table, faded
  // Its scale bar: 525 px * L / 0.7 m (the median depth in the crop) at the panel's scale.
  const Rect& c = l.panels[2];
  const ScaleBar round = round_scale_bar(525 / 0.7 * l.scale, c.width);
  const double expected_px = round.metres * 525 / 0.7 * l.scale * o.dpi / kPointsPerInch;
  int longest = 0, at_x = 0;
  for (int y = static_cast<int>((c.y + c.height * 0.75) * o.dpi / 72);
       y < static_cast<int>((c.y + c.height) * o.dpi / 72); ++y)
    for (int x = static_cast<int>((c.x + c.width / 2) * o.dpi / 72), run = 0;
         x < static_cast<int>((c.x + c.width) * o.dpi / 72); ++x) {
      run = png.at(x, y).r < 60 && png.at(x, y).g < 60 ? run + 1 : 0;
      if (run > longest) longest = run, at_x = x;
    }
  EXPECT_NEAR(longest, expected_px, 1.5);
  EXPECT_GT(at_x, (c.x + c.width * 0.75) * o.dpi / 72);  // its right end near the right edge
}

TEST(SamplingFigure, SameInputGivesSameBytesAndSvgAndPdfRenderBack) {
  testing::ScratchDir dir;
  const cv::Mat depth = scene();
  const sessions::AntipodalSample s = sample();
  SamplingFigureOptions o;
  o.dpi = 100;
  o.width_in = 6;
  for (const std::string ext : {".png", ".svg", ".pdf"}) {
    write_sampling_figure(depth, s, {}, kCamera, kGripper, o, dir / ("a" + ext));
    write_sampling_figure(depth, s, {}, kCamera, kGripper, o, dir / ("b" + ext));
    EXPECT_EQ(read_file(dir / ("a" + ext)), read_file(dir / ("b" + ext))) << ext;
  }
  const PngImage png = read_png_image(dir / "a.png");
  EXPECT_EQ(png.width, 600);
  for (const std::string format : {"svg", "pdf"}) {
    const testing::CommandResult back =
        testing::render_back(dir / ("a." + format), dir / (format + ".png"), o.dpi);
    if (back.exit_code == 127) continue;  // the tool is not installed
    EXPECT_EQ(back.exit_code, 0) << back.err;
  }
  const SamplingFigureLayout l = sampling_figure_layout(depth, s, {}, o);
  for (const char* name : {"svg.png", "pdf.png"}) {
    if (!std::filesystem::exists(dir / name)) continue;
    const PngImage back = read_png_image(dir / name);
    EXPECT_NEAR(back.width, png.width, 1) << name;
    EXPECT_NEAR(back.height, png.height, 1) << name;
    EXPECT_LE(distance(pixel_at(back, l, 0, {160, 90}, o.dpi), {255, 255, 255}), 12) << name;
    EXPECT_LE(distance(pixel_at(back, l, 0, {160, 120}, o.dpi), {0, 0, 0}), 12) << name;
    EXPECT_LE(
        distance(pixel_at(back, l, 2, {115, 75}, o.dpi), pixel_at(png, l, 2, {115, 75}, o.dpi)), 12)
        << name;
  }
}

TEST(SamplingFigure, BadInputNamesTheFile) {
  testing::ScratchDir dir;
  const cv::Mat depth = scene();
  const sessions::AntipodalSample s = sample();
  testing::expect_file_error(
      [&] { write_sampling_figure(depth, s, {}, kCamera, kGripper, {}, dir / "s.gif"); },
      dir / "s.gif", "unknown figure format \".gif\"");
  testing::expect_file_error(
      [&] { write_sampling_figure(depth, s, {true}, kCamera, kGripper, {}, dir / "s.png"); },
      dir / "s.png", "1 flags for 2 grasps");
  SamplingFigureOptions bad;
  bad.width_in = 0;
  testing::expect_file_error(
      [&] { write_sampling_figure(depth, s, {}, kCamera, kGripper, bad, dir / "s.png"); },
      dir / "s.png", "width_in must be a positive number of inches, got 0");
  bad = {};
  bad.columns = 4;
  testing::expect_file_error(
      [&] { write_sampling_figure(depth, s, {}, kCamera, kGripper, bad, dir / "s.png"); },
      dir / "s.png", "columns must be 1, 2 or 3, got 4");
  bad = {};
  bad.font_pt = -1;
  testing::expect_file_error(
      [&] { write_sampling_figure(depth, s, {}, kCamera, kGripper, bad, dir / "s.png"); },
      dir / "s.png", "font_pt must be 0 or a positive number of points, got -1");
  testing::expect_file_error(
      [&] {
        write_sampling_figure(cv::Mat(4, 4, CV_8UC1), s, {}, kCamera, kGripper, {}, dir / "s.png");
      },
      dir / "s.png", "float32");
  EXPECT_FALSE(std::filesystem::exists(dir / "s.png"));
}

}  // namespace
}  // namespace graspscope::overlays
