// The strip figure: its boxes' statistics are matplotlib's (boxplot_stats, numpy's percentile),
// drawn where the layout says; names and counts never meet and stay on the page for 1 to 20
// groups of short and long names; the same input gives the same bytes; bad input names the file.
#include "graspscope/overlays/strip_figure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>

#include "box_stats.hpp"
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

std::vector<std::vector<double>> sample_sets() {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::vector<std::vector<double>> sets = {
      {0.5},                               // one value
      {0.2, 0.7},                          // two
      {0.3, 0.3, 0.3, 0.3},                // ties: a box of no height
      {0.40, 0.45, 0.5, 0.55, 0.6, 0.0},   // a low outlier: the whisker stops at 0.4
      {0.1, 0.52, 0.5, 0.55, 0.48, 0.97},  // outliers on both sides
      {0.0, 0.0, 0.0, 0.0, 1.0},           // whisker high at the quartile: nothing within reach
  };
  for (int n : {7, 12, 50}) {
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(std::pow(uniform(random), 3));
    sets.push_back(v);
  }
  return sets;
}

TEST(StripFigure, BoxStatisticsAreMatplotlibs) {
  ScratchDir dir;
  const auto sets = sample_sets();
  std::ostringstream json;
  json.precision(17);
  json << "[";
  for (std::size_t s = 0; s < sets.size(); ++s) {
    json << (s ? ", [" : "[");
    for (std::size_t i = 0; i < sets[s].size(); ++i) json << (i ? ", " : "") << sets[s][i];
    json << "]";
  }
  json << "]";
  graspscope::testing::write_text(dir / "sets.json", json.str());
  // One line per set: numpy's 25th, 50th, 75th and 10th percentiles, then matplotlib's whiskers.
  const auto result = graspscope::testing::run_python(
      "import json, sys\n"
      "import numpy as np\n"
      "from matplotlib import cbook\n"
      "for x in json.load(open(sys.argv[1])):\n"
      "    s = cbook.boxplot_stats(np.array(x), whis=1.5)[0]\n"
      "    p = np.percentile(x, [25, 50, 75, 10])\n"
      "    assert abs(p[0] - s['q1']) < 1e-15 and abs(p[2] - s['q3']) < 1e-15\n"
      "    print(' '.join(repr(float(v)) for v in [*p, s['whislo'], s['whishi']]))\n",
      graspscope::testing::quoted(dir / "sets.json"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  std::istringstream lines(result.out);
  for (const auto& set : sets) {
    double q1, median, q3, p10, low, high;
    ASSERT_TRUE(lines >> q1 >> median >> q3 >> p10 >> low >> high);
    const BoxStats b = box_stats(set);
    EXPECT_NEAR(b.q1, q1, 1e-15);
    EXPECT_NEAR(b.median, median, 1e-15);
    EXPECT_NEAR(b.q3, q3, 1e-15);
    EXPECT_NEAR(percentile(set, 10), p10, 1e-15);
    EXPECT_EQ(b.whisker_low, low) << set.size();
    EXPECT_EQ(b.whisker_high, high) << set.size();
  }
}

StripGroup group(std::string name, std::vector<double> values) {
  return {std::move(name), std::move(values)};
}

TEST(StripFigure, BoxAndPointsAreDrawnWhereTheLayoutSays) {
  ScratchDir dir;
  StripFigure f;
  // q1 0.1, median 0.5, q3 0.9; whiskers at 0 and 1.
  f.groups = {group("analytic", {0.0, 0.1, 0.5, 0.9, 1.0})};
  write_strip_figure(f, dir / "s.png");
  const StripFigureLayout l = strip_figure_layout(f, dir / "s.png");
  const PngImage png = read_png_image(dir / "s.png");
  EXPECT_EQ(png.width, png_pixels(l.width_pt / kPointsPerInch, f.dpi));
  EXPECT_EQ(png.height, png_pixels(l.height_pt / kPointsPerInch, f.dpi));
  EXPECT_EQ(png.width, png_pixels(3.2, f.dpi));  // the least width for one group
  const double px = f.dpi / kPointsPerInch;
  const auto y_of = [&](double v) {
    return l.plot.y + l.plot.height * (l.y_hi - v) / (l.y_hi - l.y_lo);
  };
  const auto at = [&](double x_pt, double y_pt) {
    return png.at(static_cast<int>(x_pt * px), static_cast<int>(y_pt * px));
  };
  // Near the box's right edge, clear of the points: the quartiles' edges, the median, the fill.
  const double x = l.group_x[0] + 0.9 * l.box_half_width;
  EXPECT_LT(distance(at(x, y_of(0.1)), {70, 70, 70}), 60);
  EXPECT_LT(distance(at(x, y_of(0.9)), {70, 70, 70}), 60);
  EXPECT_LT(distance(at(x, y_of(0.5)), {0, 0, 0}), 30);
  EXPECT_LT(distance(at(x, y_of(0.3)), {236, 236, 236}), 6);
  EXPECT_LT(distance(at(x, y_of(0.7)), {236, 236, 236}), 6);
  // Outside the box (beyond its half width and above q3): white or grid, no fill.
  EXPECT_GT(at(l.group_x[0] + 1.3 * l.box_half_width, y_of(0.7)).r, 240);
  // The first point sits on the group's centre in viridis' colour of its value (0): where the
  // whisker's cap crosses it, around the centre at its row.
  const Rgb zero = Colormap::named("viridis").at(0.0);
  int found = 0;
  for (double dx = -1.5; dx <= 1.5; dx += 0.5)
    found += distance(at(l.group_x[0] + dx, y_of(0.0) - 1.6), zero) < 40;
  EXPECT_GT(found, 3);
  // The axis holds the values with room for the points.
  EXPECT_LT(l.y_lo, 0);
  EXPECT_GT(l.y_hi, 1);
  EXPECT_GE(y_of(1.0) - 2.6, l.plot.y);
  EXPECT_LE(y_of(0.0) + 2.6, l.plot.y + l.plot.height);
}

testing::NamedBoxes boxes_of(const StripFigureLayout& l) {
  testing::NamedBoxes boxes{{"plot", l.plot}, {"y label", l.y_label}};
  for (std::size_t i = 0; i < l.names.size(); ++i) {
    boxes.push_back({"name " + std::to_string(i), l.names[i]});
    boxes.push_back({"count " + std::to_string(i), l.counts[i]});
  }
  return boxes;
}

const std::vector<std::string> kLongNames = {
    "analytic",    "onnx:gqcnn_binary",       "onnx:guant_six_class_model_v2",
    "predictions", "uniform_random_baseline", "analytic-robust-ferrari-canny"};

StripFigure figure_of(std::size_t groups, bool long_names) {
  StripFigure f;
  f.title = "best E per scorer across objects";
  for (std::size_t g = 0; g < groups; ++g) {
    std::vector<double> values;
    for (int i = 0; i < 12; ++i) values.push_back(std::fmod(0.37 * i + 0.11 * g, 1.0));
    f.groups.push_back(group(long_names ? kLongNames[g % kLongNames.size()] + std::to_string(g)
                                        : "s" + std::to_string(g),
                             values));
  }
  return f;
}

// Ink (pixels darker than light grey) under the axis' ticks that lies in none of the names' boxes,
// each widened by a pixel.
int ink_outside_names(const PngImage& png, const StripFigureLayout& l, double dpi) {
  const double px = dpi / kPointsPerInch;
  int n = 0;
  for (int y = static_cast<int>((l.plot.y + l.plot.height + 4) * px) + 1; y < png.height; ++y)
    for (int x = 0; x < png.width; ++x) {
      const Rgb p = png.at(x, y);
      if (p.r + p.g + p.b > 3 * 200) continue;
      bool inside = false;
      for (const Rect& r : l.names)
        inside = inside || (x + 1 >= r.x * px && x <= (r.x + r.width) * px + 1 &&
                            y + 1 >= r.y * px && y <= (r.y + r.height) * px + 1);
      n += !inside;
    }
  return n;
}

TEST(StripFigure, LabelsNeverMeetAndStayOnThePage) {
  ScratchDir dir;
  for (std::size_t groups : {1, 2, 6, 12, 20}) {
    for (bool long_names : {false, true}) {
      for (double width : {0.0, 6.4}) {
        StripFigure f = figure_of(groups, long_names);
        f.width_in = width;
        if (groups == 20 && width > 0) f.width_in = 10;  // 24 pt a group at least
        const std::string what = std::to_string(groups) + (long_names ? " long" : " short") +
                                 " names at " + std::to_string(f.width_in) + " in";
        const StripFigureLayout l = strip_figure_layout(f, dir / "s.png");
        ASSERT_EQ(l.names.size(), groups);
        testing::expect_apart_on_page(boxes_of(l), l.width_pt, l.height_pt, what);
        for (std::size_t i = 0; i < groups; ++i) {
          // Names under the axis, counts over the plot, both centred on their group.
          EXPECT_GT(l.names[i].y, l.plot.y + l.plot.height) << what;
          EXPECT_LT(l.counts[i].y + l.counts[i].height, l.plot.y) << what;
          EXPECT_NEAR(l.names[i].x + l.names[i].width / 2, l.group_x[i], 1e-9) << what;
          EXPECT_NEAR(l.counts[i].x + l.counts[i].width / 2, l.group_x[i], 1e-9) << what;
        }
        // The y label along the plot, within its height.
        EXPECT_GE(l.y_label.y, l.plot.y) << what;
        EXPECT_LE(l.y_label.y + l.y_label.height, l.plot.y + l.plot.height) << what;
        EXPECT_GT(l.y_label.height, 50) << what;
        // The plot keeps most of the page's height.
        EXPECT_GT(l.plot.height, 0.4 * l.height_pt) << what;
        if (!long_names) {
          EXPECT_FALSE(l.upright_names) << what;
        }
      }
    }
  }
  // Long names in a narrow figure stand upright; the figure is drawn as measured.
  StripFigure f = figure_of(12, true);
  f.width_in = 6.4;
  const StripFigureLayout l = strip_figure_layout(f, dir / "u.png");
  EXPECT_TRUE(l.upright_names);
  EXPECT_GT(l.names[0].height, l.names[0].width);
  {
    LayoutRecorder recorder;
    write_strip_figure(f, dir / "u.png");
    // The page as drawn: the plot a panel, every text apart from it and the others.
    ASSERT_EQ(recorder.pages().size(), 1u);
    for (const std::string& problem : layout_problems(recorder.pages().front()))
      ADD_FAILURE() << problem;
  }
  const PngImage png = read_png_image(dir / "u.png");
  EXPECT_EQ(png.width, png_pixels(6.4, f.dpi));
  EXPECT_EQ(png.height, png_pixels(3, f.dpi));
  EXPECT_EQ(ink_outside_names(png, l, f.dpi), 0);
  // Six long names at the width from their count lie across, wrapped, where measured.
  const StripFigure six = figure_of(6, true);
  const StripFigureLayout across = strip_figure_layout(six, dir / "a.png");
  EXPECT_FALSE(across.upright_names);
  write_strip_figure(six, dir / "a.png");
  const PngImage a = read_png_image(dir / "a.png");
  EXPECT_EQ(ink_outside_names(a, across, six.dpi), 0);
  EXPECT_GT(ink_outside_names(a, l, six.dpi), 100);  // the check sees ink elsewhere
}

TEST(StripFigure, SameInputSameBytes) {
  ScratchDir dir;
  const StripFigure f = figure_of(6, true);
  for (const char* ext : {".png", ".svg", ".pdf"}) {
    write_strip_figure(f, dir / (std::string("a") + ext));
    write_strip_figure(f, dir / (std::string("b") + ext));
    EXPECT_EQ(graspscope::testing::read_text(dir / (std::string("a") + ext)),
              graspscope::testing::read_text(dir / (std::string("b") + ext)))
        << ext;
  }
  // The values move the points: another value, other bytes.
  StripFigure g = f;
  g.groups[0].values[0] = 0.99;
  write_strip_figure(g, dir / "c.png");
  EXPECT_NE(graspscope::testing::read_text(dir / "a.png"),
            graspscope::testing::read_text(dir / "c.png"));
  // An empty group draws nothing but its name and "n = 0".
  g.groups[1].values.clear();
  write_strip_figure(g, dir / "d.png");
  EXPECT_TRUE(fs::exists(dir / "d.png"));
}

TEST(StripFigure, BadInputNamesTheFile) {
  ScratchDir dir;
  const fs::path out = dir / "s.png";
  const auto expect = [&](StripFigure f, const std::string& reason,
                          const fs::path& path = fs::path()) {
    const fs::path file = path.empty() ? out : path;
    graspscope::testing::expect_file_error([&] { write_strip_figure(f, file); }, file, reason);
    EXPECT_FALSE(fs::exists(file)) << reason;
  };
  StripFigure f;
  expect(f, "needs a group");
  f.groups = {group("a", {}), group("b", {})};
  expect(f, "needs a value");
  f.groups = {group("a", {0.5, std::nan("")})};
  expect(f, "not finite");
  f.groups = {group("a", {0.5, INFINITY})};
  expect(f, "not finite");
  f.groups = {group("a", {0.5})};
  f.y_min = 1;
  expect(f, "y_min < y_max");
  f.y_min = 0;
  f.height_in = 0;
  expect(f, "height_in");
  f.height_in = 3;
  f.width_in = -1;
  expect(f, "width_in");
  f.width_in = 0;
  f.colormap = "rainbow";
  expect(f, "rainbow");
  f.colormap = "viridis";
  expect(f, "unknown figure format", dir / "s.jpg");
  StripFigure narrow = figure_of(20, false);
  narrow.width_in = 4;
  expect(narrow, "widen the figure");
  // Values outside [y_min, y_max] widen the axis rather than vanish.
  f.groups = {group("a", {-0.5, 1.5})};
  const StripFigureLayout l = strip_figure_layout(f, out);
  EXPECT_LT(l.y_lo, -0.5);
  EXPECT_GT(l.y_hi, 1.5);
}

}  // namespace
}  // namespace graspscope::overlays
