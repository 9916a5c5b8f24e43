// The grid of final grasps: each cell shows its item's depth around its grasp (moved inside the
// image at its edges) and the grasp in the colour of its E; empty cells are frames saying why;
// names, captions, cells and the colour bar never meet and stay on the page for 1 to 20 rows and
// 1 to 6 columns of short and long names; the same input gives the same bytes; bad input names
// the file.
#include "graspscope/overlays/grasp_grid_figure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "layout_checks.hpp"
#include "test_support.hpp"

namespace graspscope::overlays {
namespace {

namespace fs = std::filesystem;
using graspscope::testing::ScratchDir;

int distance(Rgb a, Rgb b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
}

// Pixels of png within rect (points) near colour c.
int count_near(const PngImage& png, const Rect& rect, double dpi, Rgb c, int tolerance = 12) {
  const double px = dpi / kPointsPerInch;
  int n = 0;
  for (int y = static_cast<int>(rect.y * px); y < static_cast<int>((rect.y + rect.height) * px);
       ++y)
    for (int x = static_cast<int>(rect.x * px); x < static_cast<int>((rect.x + rect.width) * px);
         ++x)
      n += distance(png.at(x, y), c) <= tolerance;
  return n;
}

// A table at 0.7 m, a disc at 0.66 m around (cx, cy), a 6 x 6 px patch without returns at
// (patch_x, patch_y).
GraspGridCell item(double cx, double cy, double expected, int quality_class, int patch_x,
                   int patch_y) {
  GraspGridCell c;
  c.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(0.7));
  for (int r = 0; r < 480; ++r)
    for (int col = 0; col < 640; ++col)
      if (std::hypot(col - cx, r - cy) < 30) c.depth.at<float>(r, col) = 0.66f;
  c.depth(cv::Rect(patch_x, patch_y, 6, 6)) = 0.0f;
  c.intrinsics = render::primesense_intrinsics();
  c.grasp.center = {cx, cy};
  c.grasp.depth = 0.68;
  c.expected = expected;
  c.quality_class = quality_class;
  return c;
}

TEST(GraspGridFigure, CellsShowTheirGraspInTheColourOfItsE) {
  ScratchDir dir;
  GraspGridFigure f;
  f.rows = {"pawn", "vase"};
  f.columns = {"analytic", "gqcnn"};
  GraspGridCell failed;
  failed.note = "failed";
  // (0, 0): centred, a patch 20 px below the grasp; (0, 1): a grasp near the image's top-left
  // corner, the patch in the corner; (1, 0) failed, (1, 1) missing.
  f.cells = {item(320, 240, 0.9, 4, 317, 257), item(4, 12, 0.1, 0, 0, 0), failed, {}};
  write_grasp_grid_figure(f, dir / "g.png");
  const GraspGridLayout l = grasp_grid_layout(f, dir / "g.png");
  const PngImage png = read_png_image(dir / "g.png");
  EXPECT_EQ(png.width, png_pixels(l.width_pt / kPointsPerInch, f.dpi));
  EXPECT_EQ(png.height, png_pixels(l.height_pt / kPointsPerInch, f.dpi));
  const Colormap viridis = Colormap::named("viridis");
  const Rgb high = viridis.at(0.9), low = viridis.at(0.1);
  EXPECT_GT(count_near(png, l.cells[0], f.dpi, high), 40);
  EXPECT_EQ(count_near(png, l.cells[0], f.dpi, low), 0);
  EXPECT_GT(count_near(png, l.cells[1], f.dpi, low), 40);
  EXPECT_EQ(count_near(png, l.cells[1], f.dpi, high), 0);
  // The crop is 3 openings a side (the opening: 0.05 m at 0.68 m), centred on the grasp, pixel
  // centres at integers: the patch (317..322, 257..262), 20 px below the grasp, shows there.
  const double side = std::ceil(3 * f.cells[0].grasp.width_px(f.cells[0].intrinsics));
  const double per_pixel = l.cells[0].width / side, px = f.dpi / kPointsPerInch;
  const auto shows = [&](const Rect& cell, double x0, double y0, double x, double y) {
    return png.at(static_cast<int>((cell.x + (x - x0 + 0.5) * per_pixel) * px),
                  static_cast<int>((cell.y + (y - y0 + 0.5) * per_pixel) * px));
  };
  // The no-return colour, faded towards white by 0.45 as the depth is.
  const auto fade = [](std::uint8_t v) {
    return static_cast<std::uint8_t>(std::lround(0.55 * v + 0.45 * 255));
  };
  const Rgb none{fade(kNoReturnColor.r), fade(kNoReturnColor.g), fade(kNoReturnColor.b)};
  const double x0 = std::round(320 - side / 2), y0 = std::round(240 - side / 2);
  EXPECT_LT(distance(shows(l.cells[0], x0, y0, 320, 260), none), 8);
  EXPECT_GT(distance(shows(l.cells[0], x0, y0, 320, 250), none), 100);  // the disc, above it
  // At the corner the crop is moved inside the image: the patch (0..5, 0..5) at its top-left.
  EXPECT_LT(distance(shows(l.cells[1], 0, 0, 2, 2), none), 8);
  EXPECT_GT(distance(shows(l.cells[1], 0, 0, 8, 2), none), 100);
  // The empty cells: white inside a light frame, no depth.
  for (std::size_t i : {2u, 3u}) {
    const Rect& c = l.cells[i];
    const Rect inside{c.x + 2, c.y + 2, c.width - 4, c.height / 3};
    EXPECT_EQ(count_near(png, inside, f.dpi, {255, 255, 255}, 0),
              count_near(png, inside, f.dpi, {255, 255, 255}, 1000))
        << i;
    EXPECT_GT(count_near(png, {c.x - 0.5, c.y + 4, 1.5, c.height - 8}, f.dpi, {200, 200, 200}, 90),
              0)
        << i;
    EXPECT_EQ(l.captions[i].width, 0) << i;
  }
  EXPECT_GT(l.captions[0].width, 0);
}

testing::NamedBoxes boxes_of(const GraspGridLayout& l) {
  testing::NamedBoxes boxes{
      {"title", l.title}, {"colour bar", l.colorbar}, {"colour bar labels", l.colorbar_labels}};
  for (std::size_t i = 0; i < l.cells.size(); ++i) {
    boxes.push_back({"cell " + std::to_string(i), l.cells[i]});
    boxes.push_back({"caption " + std::to_string(i), l.captions[i]});
  }
  for (std::size_t r = 0; r < l.row_labels.size(); ++r)
    boxes.push_back({"row label " + std::to_string(r), l.row_labels[r]});
  for (std::size_t c = 0; c < l.column_labels.size(); ++c)
    boxes.push_back({"column label " + std::to_string(c), l.column_labels[c]});
  return boxes;
}

GraspGridFigure grid_of(std::size_t rows, std::size_t columns, bool long_names) {
  GraspGridFigure f;
  f.title = long_names ? "the final grasp of every scorer on every object of the batch, with a "
                         "title long enough to need two lines at most widths"
                       : "final grasps";
  for (std::size_t r = 0; r < rows; ++r)
    f.rows.push_back(long_names ? "mug_with_a_very_long_descriptive_name_" + std::to_string(r)
                                : "obj" + std::to_string(r));
  for (std::size_t c = 0; c < columns; ++c)
    f.columns.push_back(long_names ? "onnx:assets/models/guant_six_class_" + std::to_string(c)
                                   : "s" + std::to_string(c));
  static const GraspGridCell base = item(320, 240, 0, 0, 0, 0);  // cells share its depth
  for (std::size_t i = 0; i < rows * columns; ++i) {
    GraspGridCell c;
    if (i % 5 == 3) {
      c.note = "failed";
    } else {
      c = base;
      c.expected = std::fmod(0.31 * i, 1.0);
      c.quality_class = static_cast<int>(i % 6);
    }
    f.cells.push_back(c);
  }
  return f;
}

// Ink (pixels darker than light grey) outside every box of the layout, each widened by half a
// frame line (0.3 pt) and a pixel.
int ink_outside(const PngImage& png, const testing::NamedBoxes& boxes, double dpi) {
  const double px = dpi / kPointsPerInch;
  int n = 0;
  for (int y = 0; y < png.height; ++y)
    for (int x = 0; x < png.width; ++x) {
      const Rgb p = png.at(x, y);
      if (p.r + p.g + p.b > 3 * 200) continue;
      bool inside = false;
      for (const auto& [name, r] : boxes)
        inside = inside || (x + 1 >= (r.x - 0.3) * px && x <= (r.x + r.width + 0.3) * px + 1 &&
                            y + 1 >= (r.y - 0.3) * px && y <= (r.y + r.height + 0.3) * px + 1);
      n += !inside;
    }
  return n;
}

TEST(GraspGridFigure, LabelsCellsAndBarNeverMeetAndStayOnThePage) {
  ScratchDir dir;
  for (std::size_t rows : {1, 2, 12, 20}) {
    for (std::size_t columns : {1, 3, 6}) {
      for (bool long_names : {false, true}) {
        for (double cell_in : {0.8, 1.4}) {
          GraspGridFigure f = grid_of(rows, columns, long_names);
          f.cell_in = cell_in;
          const std::string what = std::to_string(rows) + " x " + std::to_string(columns) +
                                   (long_names ? " long" : " short") + " at " +
                                   std::to_string(cell_in) + " in";
          const GraspGridLayout l = grasp_grid_layout(f, dir / "g.png");
          ASSERT_EQ(l.cells.size(), rows * columns);
          testing::expect_apart_on_page(boxes_of(l), l.width_pt, l.height_pt, what);
          // Names beside their row and above their column; captions under their cell.
          for (std::size_t r = 0; r < rows; ++r) {
            const Rect& label = l.row_labels[r];
            const Rect& first = l.cells[r * columns];
            EXPECT_LT(label.x + label.width, first.x) << what;
            EXPECT_NEAR(label.y + label.height / 2, first.y + first.height / 2, 1e-9) << what;
          }
          for (std::size_t c = 0; c < columns; ++c) {
            const Rect& label = l.column_labels[c];
            EXPECT_LT(label.y + label.height, l.cells[c].y) << what;
            EXPECT_NEAR(label.x + label.width / 2, l.cells[c].x + l.cells[c].width / 2, 1e-9)
                << what;
          }
          for (std::size_t i = 0; i < l.cells.size(); ++i) {
            EXPECT_NEAR(l.cells[i].width, cell_in * kPointsPerInch, 1e-9);
            if (l.captions[i].width == 0) continue;
            EXPECT_GT(l.captions[i].y, l.cells[i].y + l.cells[i].height) << what;
          }
          // The colour bar right of the cells, as tall as its label at least.
          EXPECT_GT(l.colorbar.x, l.cells[columns - 1].x + l.cells[columns - 1].width) << what;
          EXPECT_GE(l.colorbar.height, measure_text("expected quality", {10}).width) << what;
        }
      }
    }
  }
  // Drawn at the size measured, with long names.
  const GraspGridFigure f = grid_of(3, 6, true);
  LayoutRecorder recorder;
  write_grasp_grid_figure(f, dir / "long.png");
  // The page as drawn: cells marked as panels, the colour bar as one, the text apart from them.
  ASSERT_EQ(recorder.pages().size(), 1u);
  std::size_t panels = 0, bars = 0;
  for (const LayoutBox& b : recorder.pages().front().boxes)
    panels += b.kind == BoxKind::kPanel, bars += b.kind == BoxKind::kColorbar;
  EXPECT_EQ(panels, 18u);
  EXPECT_EQ(bars, 1u);
  for (const std::string& problem : layout_problems(recorder.pages().front()))
    ADD_FAILURE() << problem;
  const GraspGridLayout l = grasp_grid_layout(f, dir / "long.png");
  const PngImage png = read_png_image(dir / "long.png");
  EXPECT_EQ(png.width, png_pixels(l.width_pt / kPointsPerInch, f.dpi));
  EXPECT_EQ(png.height, png_pixels(l.height_pt / kPointsPerInch, f.dpi));
  // What it draws lies in the boxes the layout gives: the layout is the drawing's.
  EXPECT_EQ(ink_outside(png, boxes_of(l), f.dpi), 0);
  // And the check sees ink: without the colour bar's labels' box, their ink lies outside.
  testing::NamedBoxes without = boxes_of(l);
  std::erase_if(without, [](const auto& b) { return b.first == "colour bar labels"; });
  EXPECT_GT(ink_outside(png, without, f.dpi), 100);
}

TEST(GraspGridFigure, SameInputSameBytes) {
  ScratchDir dir;
  const GraspGridFigure f = grid_of(2, 3, true);
  for (const char* ext : {".png", ".svg", ".pdf"}) {
    write_grasp_grid_figure(f, dir / (std::string("a") + ext));
    write_grasp_grid_figure(f, dir / (std::string("b") + ext));
    EXPECT_EQ(graspscope::testing::read_text(dir / (std::string("a") + ext)),
              graspscope::testing::read_text(dir / (std::string("b") + ext)))
        << ext;
  }
  GraspGridFigure g = f;
  g.cells[0].grasp.angle = 1.0;
  write_grasp_grid_figure(g, dir / "c.png");
  EXPECT_NE(graspscope::testing::read_text(dir / "a.png"),
            graspscope::testing::read_text(dir / "c.png"));
}

TEST(GraspGridFigure, BadInputNamesTheFile) {
  ScratchDir dir;
  const fs::path out = dir / "g.png";
  const auto expect = [&](const GraspGridFigure& f, const std::string& reason,
                          const fs::path& path = fs::path()) {
    const fs::path file = path.empty() ? out : path;
    graspscope::testing::expect_file_error([&] { write_grasp_grid_figure(f, file); }, file, reason);
    EXPECT_FALSE(fs::exists(file)) << reason;
  };
  GraspGridFigure f;
  expect(f, "needs a row and a column");
  f = grid_of(2, 2, false);
  f.cells.pop_back();
  expect(f, "3 cells for 2 rows x 2 columns");
  f = grid_of(2, 2, false);
  f.cells[0].depth.convertTo(f.cells[0].depth, CV_64F);
  expect(f, "cell (obj0, s0): the depth image must be float32");
  f = grid_of(2, 2, false);
  f.cells[1].expected = 1.5;
  expect(f, "cell (obj0, s1): E must be in [0, 1], got 1.5");
  f.cells[1].expected = std::nan("");
  expect(f, "E must be in [0, 1]");
  f = grid_of(2, 2, false);
  f.cells[2].grasp.center.x() = INFINITY;
  expect(f, "cell (obj1, s0): the grasp needs a finite centre");
  f = grid_of(2, 2, false);
  f.cell_in = 0;
  expect(f, "cell_in");
  f.cell_in = 1.4;
  f.dpi = -1;
  expect(f, "dpi");
  f.dpi = 150;
  f.colormap = "rainbow";
  expect(f, "rainbow");
  f.colormap = "viridis";
  expect(f, "unknown figure format", dir / "g.bmp");
}

}  // namespace
}  // namespace graspscope::overlays
