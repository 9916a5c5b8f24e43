// The CEM snapshot figures: a candidate of known E is drawn in the colour map's colour for it at
// its jaw, the best of overlapping candidates on top, elites outlined in black, outliers crossed
// and the final grasp in red; the grid wraps at four panels; the comparison shares one crop; the
// same input gives the same bytes in every format, SVG and PDF render back; bad input names the
// file.
#include "graspscope/overlays/cem_figure.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "graspscope/overlays/page_layout.hpp"
#include "test_support.hpp"

namespace graspscope::overlays {
namespace {

using sessions::CemCandidate;
using sessions::CemIteration;
using sessions::CemResult;

constexpr Rgb kRed{228, 26, 28};

const render::CameraIntrinsics kCamera = render::primesense_intrinsics();
const sessions::Gripper kGripper;

int distance(Rgb a, Rgb b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
}

// A colour of the depth image as the figures show it: faded towards white by 0.45.
Rgb faded(Rgb c) {
  auto f = [](int v) { return static_cast<std::uint8_t>(std::lround(0.55 * v + 0.45 * 255)); };
  return {f(c.r), f(c.g), f(c.b)};
}

// A table at 0.70 m (dark in gray_r: the far end) with a box at 0.66 m and a patch without
// returns; the table fades to a plain grey, on which black and the colours stand out.
cv::Mat scene() {
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.70));
  depth(cv::Rect(420, 300, 60, 50)) = 0.66;
  depth(cv::Rect(300, 220, 10, 10)) = 0.0f;
  return depth;
}

CemCandidate candidate(double x, double y, double e, bool elite = false, bool outlier = false) {
  CemCandidate c;
  c.grasp.center = {x, y};
  c.grasp.depth = 0.69;
  c.grasp.angle = 0;  // jaw axis along +x: the jaw bars are vertical
  c.quality.expected = e;
  c.elite = elite;
  c.outlier = outlier;
  return c;
}

// Seeds: a plain candidate, an elite, an outlier, and two on one place (the better listed first);
// iteration 1: a plain candidate and the best.
CemResult two_iterations() {
  CemResult cem;
  cem.iterations.resize(2);
  cem.iterations[0].index = 0;
  cem.iterations[0].candidates = {candidate(250, 200, 0.3), candidate(380, 200, 0.8, true),
                                  candidate(250, 300, 0.7, false, true), candidate(380, 300, 0.9),
                                  candidate(380, 300, 0.1)};
  cem.iterations[1].index = 1;
  cem.iterations[1].candidates = {candidate(250, 250, 0.2), candidate(380, 250, 0.6, true)};
  cem.best_iteration = 1;
  cem.best_index = 1;
  return cem;
}

// The PNG pixel of image pixel p in panel, at options' dpi.
Rgb pixel_at(const PngImage& png, const CemFigureLayout& l, std::size_t panel,
             const Eigen::Vector2d& p, double dpi) {
  const Eigen::Vector2d at = l.to_canvas(panel, p) * dpi / kPointsPerInch;
  return png.at(static_cast<int>(at.x()), static_cast<int>(at.y()));
}

// How far from colour c the closest PNG pixel within one pixel of image pixel p (in panel) is:
// a line 1 pt wide (2 px at 150 dpi) covers one of them whole wherever antialiasing puts it.
int distance_near(const PngImage& png, const CemFigureLayout& l, std::size_t panel,
                  const Eigen::Vector2d& p, double dpi, Rgb c) {
  const Eigen::Vector2d at = l.to_canvas(panel, p) * dpi / kPointsPerInch;
  int best = 3 * 255;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      best = std::min(
          best, distance(png.at(static_cast<int>(at.x()) + dx, static_cast<int>(at.y()) + dy), c));
  return best;
}

// A point on the grasp's first jaw bar, off its axis line: image pixels.
Eigen::Vector2d on_jaw(const sessions::Grasp2D& g) {
  sessions::Grasp2D jaw = g;
  jaw.width = kGripper.jaw_length;
  return g.endpoints(kCamera)[0] + Eigen::Vector2d(0, jaw.width_px(kCamera) / 4);
}

// Whether some PNG pixel within radius PNG pixels of image pixel p (in panel) is near black: the
// outline is 0.55 pt (1.1 px at 150 dpi) each side, not always a whole pixel.
bool black_near(const PngImage& png, const CemFigureLayout& l, std::size_t panel,
                const Eigen::Vector2d& p, double dpi, int radius) {
  const Eigen::Vector2d at = l.to_canvas(panel, p) * dpi / kPointsPerInch;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const Rgb c = png.at(static_cast<int>(at.x()) + dx, static_cast<int>(at.y()) + dy);
      if (c.r <= 40 && c.g <= 40 && c.b <= 40) return true;
    }
  return false;
}

TEST(CemFigure, CandidatesTakeTheirQualitysColourElitesOutlinedOutliersCrossedBestInRed) {
  testing::ScratchDir dir;
  const cv::Mat depth = scene();
  const CemResult cem = two_iterations();
  const CemFigureOptions o;
  write_cem_figure(depth, cem, kCamera, kGripper, o, dir / "cem.png");
  const PngImage png = read_png_image(dir / "cem.png");
  const CemFigureLayout l = cem_figure_layout(depth, cem, kCamera, kGripper, o);
  EXPECT_EQ(png.width, static_cast<int>(std::lround(l.width_pt / kPointsPerInch * o.dpi)));
  ASSERT_EQ(l.panels.size(), 2u);
  EXPECT_EQ(l.columns, 2);
  EXPECT_DOUBLE_EQ(l.panels[0].width, 3.0 * kPointsPerInch);
  EXPECT_DOUBLE_EQ(l.panels[0].y, l.panels[1].y);
  // The crop holds every candidate of both iterations, and the scale maps it onto the panel.
  EXPECT_LT(l.crop.x, 250 - 30);
  EXPECT_GT(l.crop.x + l.crop.width, 380 + 30);
  EXPECT_NEAR(l.scale * l.crop.width, l.panels[0].width, 1e-9);

  const Colormap viridis = Colormap::named("viridis");
  const auto& seeds = cem.iterations[0].candidates;
  const auto& drawn = cem.iterations[1].candidates;
  EXPECT_LE(distance_near(png, l, 0, on_jaw(seeds[0].grasp), o.dpi, viridis.at(0.3)), 6);
  EXPECT_LE(distance_near(png, l, 0, on_jaw(seeds[1].grasp), o.dpi, viridis.at(0.8)), 6);
  // Of two candidates on one place the better lies on top, whatever their order.
  EXPECT_LE(distance_near(png, l, 0, on_jaw(seeds[3].grasp), o.dpi, viridis.at(0.9)), 6);
  EXPECT_LE(distance_near(png, l, 1, on_jaw(drawn[0].grasp), o.dpi, viridis.at(0.2)), 6);
  // The elite has a black outline; the plain candidate on the same grey table has none.
  EXPECT_TRUE(black_near(png, l, 0, on_jaw(seeds[1].grasp), o.dpi, 4));
  EXPECT_FALSE(black_near(png, l, 0, on_jaw(seeds[0].grasp), o.dpi, 4));
  // The outlier's centre is crossed in red; the best grasp of the run is red in the last panel.
  EXPECT_LE(distance_near(png, l, 0, seeds[2].grasp.center, o.dpi, kRed), 12);
  EXPECT_LE(distance_near(png, l, 1, on_jaw(drawn[1].grasp), o.dpi, kRed), 12);
  // Where the depth has no return, its own colour shows through the fade.
  EXPECT_LE(distance(pixel_at(png, l, 0, {305, 225}, o.dpi), faded(kNoReturnColor)), 3);
  EXPECT_LE(distance(pixel_at(png, l, 1, {305, 225}, o.dpi), faded(kNoReturnColor)), 3);
  // The table, far, is black in gray_r.
  EXPECT_LE(distance(pixel_at(png, l, 0, {320, 225}, o.dpi), faded({0, 0, 0})), 3);
}

TEST(CemFigure, GridWrapsAtFourPanelsAndNamesItsPanels) {
  testing::ScratchDir dir;
  const cv::Mat depth = scene();
  CemResult cem;
  for (int i = 0; i < 6; ++i) {
    CemIteration it;
    it.index = i;
    it.candidates = {candidate(300 + 10 * i, 240, 0.1 * i)};
    cem.iterations.push_back(it);
  }
  cem.best_iteration = 5;
  const CemFigureLayout l = cem_figure_layout(depth, cem, kCamera, kGripper, {});
  ASSERT_EQ(l.panels.size(), 6u);
  EXPECT_EQ(l.columns, 4);
  EXPECT_DOUBLE_EQ(l.panels[4].x, l.panels[0].x);
  EXPECT_GT(l.panels[4].y, l.panels[3].y + l.panels[3].height);
  for (int i = 1; i < 4; ++i) EXPECT_DOUBLE_EQ(l.panels[i].y, l.panels[0].y);
  // Every panel fits on the canvas, its colour bar and labels to the right of the last column.
  for (const Rect& p : l.panels) {
    EXPECT_LE(p.x + p.width + 60, l.width_pt);
    EXPECT_LE(p.y + p.height + 15, l.height_pt);
  }
  write_cem_figure(depth, cem, kCamera, kGripper, {}, dir / "grid.svg");
  EXPECT_EQ(testing::run_command("rsvg-convert -o " + testing::quoted(dir / "grid.png") + " " +
                                 testing::quoted(dir / "grid.svg"))
                .exit_code,
            0);
}

// A run of the seeds and three iterations, side by side on the table.
CemResult four_iterations() {
  CemResult cem;
  for (int i = 0; i < 4; ++i) {
    CemIteration it;
    it.index = i;
    it.candidates = {candidate(280 + 20 * i, 240, 0.2 * i), candidate(300, 260 + 5 * i, 0.1)};
    it.candidates[0].id = 2 * i, it.candidates[1].id = 2 * i + 1;
    cem.iterations.push_back(it);
  }
  cem.best_iteration = 3;
  return cem;
}

TEST(CemFigure, AtAColumnsWidthFourPanelsWrapTwoByTwoAndNothingMeets) {
  testing::ScratchDir dir;
  const cv::Mat depth = scene();
  const CemResult cem = four_iterations();
  for (const double width : {3.5, 7.0}) {
    CemFigureOptions o;
    o.width_in = width;
    o.font_pt = 7;
    const CemFigureLayout l = cem_figure_layout(depth, cem, kCamera, kGripper, o);
    EXPECT_NEAR(l.width_pt, width * kPointsPerInch, 1e-6);
    ASSERT_EQ(l.panels.size(), 4u);
    if (width == 3.5) {
      // 2 x 2: panels 0 and 2 share a column, 0 and 1 a row, the second row below the first.
      EXPECT_EQ(l.columns, 2);
      EXPECT_DOUBLE_EQ(l.panels[2].x, l.panels[0].x);
      EXPECT_DOUBLE_EQ(l.panels[3].x, l.panels[1].x);
      EXPECT_DOUBLE_EQ(l.panels[1].y, l.panels[0].y);
      EXPECT_DOUBLE_EQ(l.panels[3].y, l.panels[2].y);
      EXPECT_GT(l.panels[2].y, l.panels[1].y + l.panels[1].height);
    } else {
      EXPECT_EQ(l.columns, 4);  // a row of four panels over an inch wide
      for (const Rect& p : l.panels) EXPECT_DOUBLE_EQ(p.y, l.panels[0].y);
    }
    for (const Rect& p : l.panels) EXPECT_GE(p.width, kMinCemPanelIn * kPointsPerInch);
    LayoutRecorder recorder;
    write_cem_figure(depth, cem, kCamera, kGripper, o, dir / "grid.png");
    ASSERT_EQ(recorder.pages().size(), 1u);
    const PageLayout& page = recorder.pages().front();
    EXPECT_EQ(layout_problems(page, 7), std::vector<std::string>{}) << width;
    std::size_t panels = 0, bars = 0, legends = 0;
    for (const LayoutBox& b : page.boxes) {
      panels += b.kind == BoxKind::kPanel;
      bars += b.kind == BoxKind::kColorbar;
      legends += b.kind == BoxKind::kLegend;
    }
    EXPECT_EQ(panels, 4u);
    EXPECT_EQ(bars, 1u);
    EXPECT_EQ(legends, 1u);
  }
}

TEST(CemFigure, SameInputGivesSameBytesAndSvgAndPdfRenderBack) {
  testing::ScratchDir dir;
  const cv::Mat depth = scene();
  const CemResult cem = two_iterations();
  CemFigureOptions o;
  o.dpi = 100;
  for (const std::string ext : {".png", ".svg", ".pdf"}) {
    write_cem_figure(depth, cem, kCamera, kGripper, o, dir / ("a" + ext));
    write_cem_figure(depth, cem, kCamera, kGripper, o, dir / ("b" + ext));
    EXPECT_EQ(read_file(dir / ("a" + ext)), read_file(dir / ("b" + ext))) << ext;
  }
  const Colormap viridis = Colormap::named("viridis");
  auto count_near = [](const PngImage& image, Rgb c) {
    int n = 0;
    for (const Rgb& p : image.pixels) n += distance(p, c) <= 12;
    return n;
  };
  const testing::CommandResult svg =
      testing::run_command("rsvg-convert -f png -o " + testing::quoted(dir / "svg.png") + " " +
                           testing::quoted(dir / "a.svg"));
  ASSERT_EQ(svg.exit_code, 0) << svg.err;
  EXPECT_GT(count_near(read_png_image(dir / "svg.png"), viridis.at(0.3)), 10);
  const testing::CommandResult pdf =
      testing::run_command("pdftoppm -png -r 100 -singlefile " + testing::quoted(dir / "a.pdf") +
                           " " + testing::quoted(dir / "pdf"));
  ASSERT_EQ(pdf.exit_code, 0) << pdf.err;
  const PngImage back = read_png_image(dir / "pdf.png");
  const PngImage png = read_png_image(dir / "a.png");
  EXPECT_NEAR(back.width, png.width, 1);
  EXPECT_NEAR(back.height, png.height, 1);
  EXPECT_GT(count_near(back, viridis.at(0.3)), 10);
  EXPECT_GT(count_near(back, kRed), 10);
}

TEST(CemFigure, BadInputNamesTheFile) {
  testing::ScratchDir dir;
  const cv::Mat depth = scene();
  const CemResult cem = two_iterations();
  testing::expect_file_error(
      [&] { write_cem_figure(depth, cem, kCamera, kGripper, {}, dir / "cem.bmp"); },
      dir / "cem.bmp", "unknown figure format \".bmp\"");
  EXPECT_FALSE(std::filesystem::exists(dir / "cem.bmp"));
  testing::expect_file_error(
      [&] { write_cem_figure(depth, CemResult{}, kCamera, kGripper, {}, dir / "empty.png"); },
      dir / "empty.png", "no iterations");
  CemResult bad_best = cem;
  bad_best.best_index = 7;
  testing::expect_file_error(
      [&] { write_cem_figure(depth, bad_best, kCamera, kGripper, {}, dir / "best.png"); },
      dir / "best.png", "best grasp (iteration 1, candidate 7) does not exist");
  CemResult no_depth = cem;
  no_depth.iterations[1].candidates[0].grasp.depth = 0;
  testing::expect_file_error(
      [&] { write_cem_figure(depth, no_depth, kCamera, kGripper, {}, dir / "grasp.png"); },
      dir / "grasp.png", "iteration 1, candidate 0: its grasp cannot be drawn");
  cv::Mat wide;
  depth.convertTo(wide, CV_64F);
  testing::expect_file_error(
      [&] { write_cem_figure(wide, cem, kCamera, kGripper, {}, dir / "depth.png"); },
      dir / "depth.png", "float32");
  CemFigureOptions o;
  o.panel_width_in = 0;
  testing::expect_file_error(
      [&] { write_cem_figure(depth, cem, kCamera, kGripper, o, dir / "width.png"); },
      dir / "width.png", "panel_width_in must be a positive number of inches, got 0");
  o = {};
  o.colormap = "nope";
  EXPECT_THROW(write_cem_figure(depth, cem, kCamera, kGripper, o, dir / "map.png"), Error);
}

TEST(CemComparisonFigure, RowsPerRunShareOneCropAndScaleWithTheFinalGraspLast) {
  testing::ScratchDir dir;
  const cv::Mat depth = scene();
  const CemResult a = two_iterations();
  CemResult b;
  b.iterations.resize(3);
  for (int i = 0; i < 3; ++i) {
    b.iterations[i].index = i;
    b.iterations[i].candidates = {candidate(150 + 20 * i, 380, 0.4 + 0.2 * i)};
  }
  b.best_iteration = 2;
  const std::vector<const CemResult*> runs{&a, &b};
  const CemFigureOptions o;
  write_cem_comparison_figure(depth, {"analytic", "network"}, runs, kCamera, kGripper, o,
                              dir / "compare.png");
  const CemFigureLayout l = cem_comparison_layout(depth, runs, kCamera, kGripper, o);
  // Two rows of the longer run's three iterations and the final grasp.
  EXPECT_EQ(l.columns, 4);
  ASSERT_EQ(l.panels.size(), 8u);
  EXPECT_DOUBLE_EQ(l.panels[4].x, l.panels[0].x);
  EXPECT_GT(l.panels[4].y, l.panels[0].y + l.panels[0].height);
  // One crop for both runs: it holds run b's candidates, far from run a's.
  EXPECT_LT(l.crop.x, 150 - 30);
  EXPECT_GT(l.crop.y + l.crop.height, 380 + 10);
  const PngImage png = read_png_image(dir / "compare.png");
  const Colormap viridis = Colormap::named("viridis");
  EXPECT_LE(
      distance_near(png, l, 0, on_jaw(a.iterations[0].candidates[0].grasp), o.dpi, viridis.at(0.3)),
      6);
  EXPECT_LE(
      distance_near(png, l, 5, on_jaw(b.iterations[1].candidates[0].grasp), o.dpi, viridis.at(0.6)),
      6);
  // The final column shows each run's best in red; run a leaves its third iteration empty.
  EXPECT_LE(distance_near(png, l, 3, on_jaw(a.best().grasp), o.dpi, kRed), 12);
  EXPECT_LE(distance_near(png, l, 7, on_jaw(b.best().grasp), o.dpi, kRed), 12);
  const Rgb empty = pixel_at(png, l, 2, on_jaw(a.best().grasp), o.dpi);
  EXPECT_EQ(distance(empty, {255, 255, 255}), 0);

  write_cem_comparison_figure(depth, {"analytic", "network"}, runs, kCamera, kGripper, o,
                              dir / "compare.pdf");
  EXPECT_EQ(testing::run_command("pdftoppm -png -r 72 -singlefile " +
                                 testing::quoted(dir / "compare.pdf") + " " +
                                 testing::quoted(dir / "back"))
                .exit_code,
            0);
  testing::expect_file_error(
      [&] {
        write_cem_comparison_figure(depth, {"analytic"}, runs, kCamera, kGripper, o,
                                    dir / "names.png");
      },
      dir / "names.png", "one name per CEM run is needed: 1 names for 2 runs");
  testing::expect_file_error(
      [&] {
        write_cem_comparison_figure(depth, {"analytic", "network"}, {&a, nullptr}, kCamera,
                                    kGripper, o, dir / "null.png");
      },
      dir / "null.png", "CEM run \"network\" is missing");
  testing::expect_file_error(
      [&] {
        write_cem_comparison_figure(depth, {"analytic", "network"}, runs, kCamera, kGripper, o,
                                    dir / "compare.tiff");
      },
      dir / "compare.tiff", "unknown figure format");
}

}  // namespace
}  // namespace graspscope::overlays
