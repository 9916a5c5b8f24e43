// Charts and the label figures: nice ticks and their labels, histogram bins against numpy,
// bars and lines at the pixels their values map to, stacked panels, the threshold arrow of the
// metric histogram found in the written PNG, grouped bars in proportion, nothing drawn against the
// figure's edge, and the errors.
#include "chart.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/label_figures.hpp"
#include "test_support.hpp"

namespace graspscope::overlays {
namespace {

using testing::ScratchDir;

std::string labels(const std::vector<Tick>& ticks) {
  std::string joined;
  for (const Tick& t : ticks) {
    if (t.label.empty()) continue;
    if (!joined.empty()) joined += ' ';
    joined += t.label;
  }
  return joined;
}

bool near(Rgb a, Rgb b, int tolerance = 40) {
  return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance &&
         std::abs(a.b - b.b) <= tolerance;
}

bool dark(Rgb p) { return p.r < 80 && p.g < 80 && p.b < 80; }

double px(double pt, double dpi = 100) { return pt * dpi / kPointsPerInch; }

// The figure leaves a white border: no label reaches the edge of the canvas.
void expect_white_border(const PngImage& image, int border = 2) {
  int ink = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const bool edge =
          x < border || y < border || x >= image.width - border || y >= image.height - border;
      if (edge && !near(image.at(x, y), Rgb{255, 255, 255}, 3)) ++ink;
    }
  }
  EXPECT_EQ(ink, 0) << "pixels drawn within " << border << " px of the edge";
}

TEST(Ticks, LinearTicksAreOneTwoFiveStepsLabelledCompactly) {
  EXPECT_EQ(labels(linear_ticks(-0.0003, 0.0153, 9)),
            "0 0.002 0.004 0.006 0.008 0.010 0.012 0.014");
  EXPECT_EQ(labels(linear_ticks(0, 1300, 6)), "0 500 1000");
  EXPECT_EQ(labels(linear_ticks(0, 25000, 6)), "0 5,000 10,000 15,000 20,000 25,000");
  EXPECT_EQ(labels(linear_ticks(-3, 3, 7)), "\u22123 \u22122 \u22121 0 1 2 3");
  EXPECT_EQ(labels(linear_ticks(0, 5e-5, 6)), "0 1e-05 2e-05 3e-05 4e-05 5e-05");
  EXPECT_EQ(labels(linear_ticks(0.3, 0.9, 2)), "0.4 0.6 0.8");  // at least two
  for (const Tick& t : linear_ticks(0.1, 0.7, 7))
    EXPECT_NEAR(t.value * 10, std::round(t.value * 10), 1e-9);
}

TEST(Ticks, LogTicksAtDecadesOrOneTwoFive) {
  EXPECT_EQ(labels(log_ticks(1e-6, 1e-2, 10)), "1e-06 1e-05 0.0001 0.001 0.01");
  EXPECT_EQ(labels(log_ticks(3e-4, 7e-3, 8)), "0.0005 0.001 0.002 0.005");
  EXPECT_EQ(labels(log_ticks(500, 20000, 8)), "500 1,000 2,000 5,000 10,000 20,000");
  EXPECT_EQ(labels(log_ticks(1e-9, 1, 5)), "1e-08 1e-06 0.0001 0.01 1");  // every 2nd decade
  const std::vector<Tick> ticks = log_ticks(1e-3, 1e-1, 10);
  EXPECT_EQ(labels(ticks), "0.001 0.002 0.005 0.01 0.02 0.05 0.1");
  EXPECT_EQ(
      std::count_if(ticks.begin(), ticks.end(), [](const Tick& t) { return t.label.empty(); }),
      2 * 6);  // 3, 4, 6, 7, 8 and 9 of two decades; 1, 2 and 5 are labelled
  EXPECT_EQ(format_count(1234567), "1,234,567");
  EXPECT_EQ(format_count(999), "999");
}

TEST(Histogram, CountsMatchNumpy) {
  const std::vector<double> values{0.0, 0.1, 0.25, 0.25, 0.5, 0.75, 0.999, 1.0, -0.1, 1.5, 0.3333};
  const std::vector<double> edges = linear_edges(0, 1, 4);
  const std::vector<double> counts = histogram_counts(values, edges);
  std::ostringstream program;
  program << "import numpy\nc, _ = numpy.histogram([";
  for (double v : values) program << v << ',';
  program << "], bins=4, range=(0, 1))\nprint(' '.join(str(int(x)) for x in c))";
  const testing::CommandResult numpy = testing::run_python(program.str());
  ASSERT_EQ(numpy.exit_code, 0) << numpy.err;
  std::ostringstream ours;
  for (std::size_t i = 0; i < counts.size(); ++i) ours << (i ? " " : "") << counts[i];
  EXPECT_EQ(ours.str() + "\n", numpy.out);
  const std::vector<double> log = log_edges(1e-4, 1e-1, 3);
  ASSERT_EQ(log.size(), 4u);
  EXPECT_NEAR(log[1], 1e-3, 1e-15);
  EXPECT_NEAR(log[2], 1e-2, 1e-15);
}

TEST(Axes, BarOfKnownHeightIsDrawnWhereExpected) {
  ScratchDir dir;
  Canvas canvas(dir / "bar.png");
  Axes axes(canvas);
  axes.set_x_limits(0, 10);
  axes.set_y_limits(0, 100);
  axes.set_x_label("metric");
  axes.set_y_label("grasps");
  const Rgb red{214, 39, 40};
  axes.add_bars({{2, 4}, {50}, red, ""});
  axes.draw();
  canvas.save();
  const PngImage image = read_png_image(dir / "bar.png");
  const double left = px(axes.x_to_pt(2)), right = px(axes.x_to_pt(4));
  const double top = px(axes.y_to_pt(50)), base = px(axes.y_to_pt(0));
  const int mid_x = static_cast<int>((left + right) / 2),
            mid_y = static_cast<int>((top + base) / 2);
  EXPECT_TRUE(near(image.at(mid_x, mid_y), red, 2));
  EXPECT_TRUE(near(image.at(mid_x, static_cast<int>(top) + 2), red, 2));
  EXPECT_FALSE(near(image.at(mid_x, static_cast<int>(top) - 2), red));
  EXPECT_TRUE(near(image.at(static_cast<int>(left) + 2, mid_y), red, 2));
  EXPECT_FALSE(near(image.at(static_cast<int>(left) - 2, mid_y), red));
  EXPECT_TRUE(near(image.at(static_cast<int>(right) - 2, mid_y), red, 2));
  EXPECT_FALSE(near(image.at(static_cast<int>(right) + 2, mid_y), red));
  // The plot area lies inside the canvas with room for the labels on every side.
  const Rect plot = axes.plot_area();
  EXPECT_GT(plot.x, 30);
  EXPECT_GT(canvas.height_pt() - (plot.y + plot.height), 25);
  expect_white_border(image);
}

TEST(Axes, VerticalLineLandsOnTheColumnOfItsValue) {
  ScratchDir dir;
  for (const Scale scale : {Scale::kLinear, Scale::kLog10}) {
    Canvas canvas(dir / "line.png");
    Axes axes(canvas);
    axes.set_x_scale(scale);
    axes.set_x_limits(scale == Scale::kLog10 ? 1e-4 : 0, scale == Scale::kLog10 ? 1e-1 : 10);
    axes.set_y_limits(0, 1);
    const double x = scale == Scale::kLog10 ? 0.002 : 6.5;
    const Rgb blue{31, 119, 180};
    axes.add_vline({x, blue, LineStyle::kSolid, 1.0, "", ""});
    axes.draw();
    canvas.save();
    const PngImage image = read_png_image(dir / "line.png");
    const int row = static_cast<int>(px(axes.y_to_pt(0.5)));
    int darkest = -1, best = 255 * 3;
    for (int c = 0; c < image.width; ++c) {
      const Rgb p = image.at(c, row);
      if (p.b > p.r + 40 && p.r + p.g + p.b < best) best = p.r + p.g + p.b, darkest = c;
    }
    // The column holding x (a pixel spans [c, c + 1)).
    EXPECT_NEAR(darkest + 0.5, px(axes.x_to_pt(x)), 1.0);
  }
}

// Pixels of the legend's border colour in the left and right halves of the plot.
std::pair<int, int> legend_border_pixels(const PngImage& image, const Axes& axes) {
  const Rect plot = axes.plot_area();
  const int mid = static_cast<int>(px(plot.x + plot.width / 2));
  std::pair<int, int> counts{0, 0};
  for (int y = static_cast<int>(px(plot.y)); y < static_cast<int>(px(plot.y + plot.height)); ++y) {
    for (int x = static_cast<int>(px(plot.x)) + 2; x < static_cast<int>(px(plot.x + plot.width));
         ++x) {
      if (near(image.at(x, y), Rgb{204, 204, 204}, 6)) (x < mid ? counts.first : counts.second)++;
    }
  }
  return counts;
}

TEST(Axes, LegendGoesWhereItCoversNoData) {
  ScratchDir dir;
  {
    // Tall bars on the right: the legend moves to the upper left.
    Canvas canvas(dir / "left.png");
    Axes axes(canvas);
    axes.add_bars({{0, 5, 10}, {10, 100}, tab10(0), "grasps"});
    axes.add_legend_text("12 not shown");
    axes.draw();
    canvas.save();
    const auto [left, right] = legend_border_pixels(read_png_image(dir / "left.png"), axes);
    EXPECT_GT(left, 100);
    EXPECT_EQ(right, 0);
    EXPECT_NEAR(axes.y_limits().second, 106, 1e-9);  // no headroom needed
  }
  {
    // Tall everywhere: upper right, with the y range raised so the bars stay under it.
    Canvas canvas(dir / "right.png");
    Axes axes(canvas);
    axes.add_bars({{0, 5, 10}, {100, 100}, tab10(0), "grasps"});
    axes.draw();
    canvas.save();
    const PngImage image = read_png_image(dir / "right.png");
    const auto [left, right] = legend_border_pixels(image, axes);
    EXPECT_EQ(left, 0);
    EXPECT_GT(right, 100);
    EXPECT_GT(axes.y_limits().second, 110);
    // Under the legend's bottom border, the bar starts only after a gap of white.
    const int column = static_cast<int>(px(axes.x_to_pt(9.5)));
    int border = -1;
    for (int y = 0; y < image.height; ++y)
      if (near(image.at(column, y), Rgb{204, 204, 204}, 6)) border = y;
    ASSERT_GT(border, 0);
    EXPECT_TRUE(near(image.at(column, border + 2), Rgb{255, 255, 255}, 3));
    EXPECT_LT(border, px(axes.y_to_pt(100)));
  }
}

TEST(Axes, StackedPanelsShareEdgesAndHeightsFollowWeights) {
  Canvas canvas("stacked.png", 6.4, 8);  // laid out only, never saved
  Axes top(canvas), middle(canvas), bottom(canvas);
  top.set_title("a title");
  top.set_panel_letter("A");
  top.add_bars({{0, 1}, {12345}, tab10(0), "legend"});
  middle.add_bars({{0, 1}, {3}, tab10(1), ""});
  bottom.add_bars({{0, 1}, {3}, tab10(2), ""});
  bottom.set_x_label("x");
  middle.set_x_tick_labels(false);
  top.set_x_tick_labels(false);
  for (Axes* a : {&top, &middle, &bottom}) a->set_y_label("grasps");
  const std::vector<Axes*> panels{&top, &middle, &bottom};
  const std::vector<double> weights{2, 1, 1};
  stack_vertically(panels, {0, 0, canvas.width_pt(), canvas.height_pt()}, 2, weights);
  const Rect a = top.plot_area(), b = middle.plot_area(), c = bottom.plot_area();
  EXPECT_NEAR(a.x, b.x, 1e-6);
  EXPECT_NEAR(a.x, c.x, 1e-6);
  EXPECT_NEAR(a.x + a.width, c.x + c.width, 1e-6);
  EXPECT_NEAR(a.height, 2 * b.height, 1e-6);
  EXPECT_NEAR(b.height, c.height, 1e-6);
  EXPECT_LT(a.y + a.height, b.y);
  EXPECT_LT(b.y + b.height, c.y);
  EXPECT_LT(c.y + c.height, canvas.height_pt() - 20);  // room for the tick labels and x label
}

// Uniform values over [lo, hi]: the bars span exactly those columns of the PNG.
struct BarSpan {
  int first = -1, last = -1, row = -1;
};
BarSpan blue_bar_span(const PngImage& image) {
  // The lowest row with blue bars (just above the x axis).
  const Rgb blue = tab10(0);
  BarSpan span;
  for (int y = image.height - 1; y >= 0 && span.row < 0; --y) {
    int count = 0;
    for (int x = 0; x < image.width; ++x) count += near(image.at(x, y), blue, 10);
    if (count > image.width / 4) span.row = y - 3;
  }
  for (int x = 0; x < image.width; ++x) {
    if (near(image.at(x, span.row), blue, 60)) {
      if (span.first < 0) span.first = x;
      span.last = x;
    }
  }
  return span;
}

// The column of the threshold's arrow: the one within the bars with the longest run of dark
// pixels above them (a glyph of the text is shorter than the arrow).
int arrow_column(const PngImage& image, const BarSpan& span) {
  int best = -1, best_run = 0;
  for (int x = span.first + 2; x < span.last - 1; ++x) {
    int run = 0;
    for (int y = 0; y < span.row; ++y) {
      run = dark(image.at(x, y)) ? run + 1 : 0;
      if (run > best_run) best_run = run, best = x;
    }
  }
  return best;
}

TEST(MetricHistogram, ThresholdArrowIsAtItsValue) {
  ScratchDir dir;
  for (const bool log_x : {false, true}) {
    MetricHistogram h;
    const int n = 20000;
    const double lo = log_x ? 1e-4 : 0.0, hi = log_x ? 1e-1 : 0.01;
    std::vector<double> values;
    for (int i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / (n - 1);
      values.push_back(log_x ? lo * std::pow(hi / lo, t) : lo + (hi - lo) * t);
    }
    h.bins = metric_bins(values, 100, log_x, "test");
    h.collisions = 1234;
    h.log_x = log_x;
    const std::filesystem::path out = dir / "histogram.png";
    write_metric_histogram(h, out);
    const PngImage image = read_png_image(out);
    EXPECT_EQ(image.width, 640);
    EXPECT_EQ(image.height, 480);
    const BarSpan span = blue_bar_span(image);
    ASSERT_GT(span.row, 0);
    ASSERT_GT(span.last - span.first, 300);
    // The bars run from lo (left edge of the first column) to hi (right edge of the last).
    const double t = log_x ? std::log(0.002 / lo) / std::log(hi / lo) : (0.002 - lo) / (hi - lo);
    const double expected = span.first + t * (span.last + 1 - span.first);
    const int column = arrow_column(image, span);
    EXPECT_NEAR(column + 0.5, expected, 2.0) << (log_x ? "log x" : "linear x");
    expect_white_border(image);
  }
}

TEST(MetricHistogram, EachEdgeSetGetsAPanelInItsColour) {
  ScratchDir dir;
  MetricHistogram h;
  std::vector<double> values;
  for (int i = 0; i < 1000; ++i) values.push_back(0.01 * i / 999.0);
  h.bins = metric_bins(values, 100, false, "test");
  h.edge_sets = {{"percentile", {0.002, 0.004, 0.006, 0.008}}, {"jenks", {0.003, 0.005}}};
  write_metric_histogram(h, dir / "edges.png");
  const PngImage image = read_png_image(dir / "edges.png");
  EXPECT_EQ(image.height, 580);  // 3.2 in for the histogram, 1.3 in a method
  int orange = 0, green = 0;
  for (const Rgb& p : image.pixels) orange += near(p, tab10(1), 20), green += near(p, tab10(2), 20);
  EXPECT_GT(orange, 4 * 50);  // four lines of at least 50 px
  EXPECT_GT(green, 2 * 50);
  expect_white_border(image);
  // The same figure twice gives the same bytes, in every format.
  for (const std::string ext : {".png", ".svg", ".pdf"}) {
    write_metric_histogram(h, dir / ("a" + ext));
    write_metric_histogram(h, dir / ("b" + ext));
    EXPECT_EQ(read_file(dir / ("a" + ext)), read_file(dir / ("b" + ext))) << ext;
  }
}

TEST(MetricHistogram, BadInputIsAnErrorNamingTheFile) {
  ScratchDir dir;
  const std::filesystem::path out = dir / "histogram.png";
  const auto bins_error = [](const std::vector<double>& values, const std::string& expected) {
    try {
      metric_bins(values, 100, false, "audit.json");
      ADD_FAILURE() << "no error for " << expected;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("audit.json: " + expected), std::string::npos)
          << e.what();
    }
  };
  bins_error({}, "no metric values");
  bins_error({0.1, 0.2, std::nan(""), 0.3}, "metric value 2 is nan");
  MetricHistogram h;
  testing::expect_file_error([&] { write_metric_histogram(h, out); }, out,
                             "n + 1 ascending finite edges");
  h.bins = metric_bins({0.1, 0.2}, 10, false, "test");
  h.edge_sets = {{"jenks", {0.2, 0.1}}};
  testing::expect_file_error([&] { write_metric_histogram(h, out); }, out,
                             "edges of method \"jenks\" must be finite and ascending");
  h.edge_sets.clear();
  testing::expect_file_error([&] { write_metric_histogram(h, dir / "h.bmp"); }, dir / "h.bmp",
                             "unknown figure format");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(ClassCounts, GroupedBarsAreInProportion) {
  ScratchDir dir;
  ClassCounts c;
  c.methods = {{"percentile", {1000, 500, 250}}, {"jenks", {1000, 800, 100}}};
  const std::filesystem::path out = dir / "classes.png";
  write_class_counts(c, out);
  const PngImage image = read_png_image(out);
  // The orange bars (the first method): runs of columns holding orange; each bar's height in
  // the middle column of its run.
  const auto orange = [&](int x, int y) { return near(image.at(x, y), tab10(1), 2); };
  std::vector<int> middles;
  int run_start = -1;
  for (int x = 0; x <= image.width; ++x) {
    bool any = false;
    for (int y = 0; x < image.width && y < image.height && !any; ++y) any = orange(x, y);
    if (any && run_start < 0) run_start = x;
    if (!any && run_start >= 0) {
      if (x - run_start > 5) middles.push_back((run_start + x) / 2);  // not a legend swatch
      run_start = -1;
    }
  }
  // The legend's swatch is a run too; it is the one not reaching the axis.
  std::vector<std::pair<int, int>> bars;  // top, bottom row
  for (int x : middles) {
    int bottom = image.height - 1;
    while (bottom > 0 && !orange(x, bottom)) --bottom;
    int top = bottom;
    while (top > 0 && orange(x, top - 1)) --top;  // the bar, not a swatch above it
    bars.push_back({top, bottom});
  }
  int axis = 0;
  for (const auto& [top, bottom] : bars) axis = std::max(axis, bottom);
  std::erase_if(bars, [&](const std::pair<int, int>& bar) { return bar.second < axis - 1; });
  ASSERT_EQ(bars.size(), 3u);
  const double h0 = axis + 1 - bars[0].first, h1 = axis + 1 - bars[1].first;
  const double h2 = axis + 1 - bars[2].first;
  EXPECT_NEAR(h1 / h0, 0.5, 0.02);
  EXPECT_NEAR(h2 / h0, 0.25, 0.02);
  expect_white_border(image);
  EXPECT_EQ(class_value_labels(6).front(), "0.0 (collision)");
  EXPECT_EQ(class_value_labels(6).back(), "1.0");
}

TEST(ClassCounts, BadInputIsAnErrorNamingTheFile) {
  ScratchDir dir;
  const std::filesystem::path out = dir / "classes.svg";
  ClassCounts c;
  testing::expect_file_error([&] { write_class_counts(c, out); }, out, "no methods");
  c.methods = {{"percentile", {1, 2, 3}}, {"threshold", {1, 2}}};
  testing::expect_file_error([&] { write_class_counts(c, out); }, out,
                             "method \"threshold\" has 2 class counts; expected 3");
}

}  // namespace
}  // namespace graspscope::overlays
