// Two-dimensional charts on a Canvas: axes with 1-2-5 ticks on linear or log10 scales, histogram
// bars, vertical lines, grouped bars of categories, a legend and panel letters. Content goes in
// as plain data; draw() lays the axes out so that no label is clipped and draws everything.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "graspscope/overlays/export.hpp"
#include "graspscope/overlays/figure_size.hpp"

namespace graspscope::overlays {

struct Margins {  // points between a frame and the plot area inside it
  double left = 0, right = 0, top = 0, bottom = 0;
};

enum class Scale { kLinear, kLog10 };
// Inside the plot area, in a corner. kBest takes the first of upper right, upper left, lower left
// and lower right that crosses the fewest lines and line labels and needs the least headroom
// above the bars (the y range grows by it unless fixed) to cover none; failing that, the corner
// covering the least. A fixed corner gets the same headroom.
enum class LegendPlace { kBest, kUpperRight, kUpperLeft, kLowerLeft, kLowerRight, kNone };

// Histogram bins as filled rectangles: bin i spans edges[i] .. edges[i + 1], from the axis
// baseline (0, or the bottom of a log axis) to heights[i].
struct Bars {
  std::vector<double> edges;    // n + 1, ascending
  std::vector<double> heights;  // n, >= 0
  Rgb color{31, 119, 180};      // tab10 C0
  std::string legend;           // its legend entry; none when empty
};

struct VLine {
  double x = 0;  // data units
  Rgb color{0, 0, 0};
  LineStyle style = LineStyle::kSolid;
  double width_pt = 1.0;
  std::string label;   // small text at the top of the line, inside the plot; none when empty
  std::string legend;  // its legend entry; none when empty
  // An arrow from its label (above it, centred on x) down to the bars under x, as the threshold
  // of the thesis's Figure 3.3, instead of a line across the plot; the y range grows to hold it.
  bool arrow = false;
};

// One bar per category, side by side with the other series' bars; one legend entry.
struct BarSeries {
  std::string name;
  Rgb color;
  std::vector<double> values;  // one per category, >= 0
};

// A line through the points (x[i], y[i]) in order, broken where a y is NaN; dots at the points
// where markers is set.
struct Curve {
  std::vector<double> x, y;  // of one size
  Rgb color{31, 119, 180};
  LineStyle style = LineStyle::kSolid;
  double width_pt = 1.5;
  bool markers = false;
  std::string legend;  // its legend entry; none when empty
};

struct Tick {
  double value = 0;
  std::string label;  // empty for a minor tick
};

// Ticks at 1, 2 or 5 times a power of ten inside [lo, hi], at most max_ticks of them (at least
// two where the range allows), labelled compactly: "0.002", "−3", "12,000", "2e-05"; no step
// below min_step (a 1-2-5 step itself: 1 for counts).
GRASPSCOPE_OVERLAYS_INTERNAL std::vector<Tick> linear_ticks(double lo, double hi, int max_ticks,
                                                            double min_step = 0);
// Labelled ticks at powers of ten (every n-th decade over wide ranges, 2 and 5 times them over
// narrow ones) labelled like %g ("1e-05", "0.001", "100"), and unlabelled minor ticks; 0 < lo.
GRASPSCOPE_OVERLAYS_INTERNAL std::vector<Tick> log_ticks(double lo, double hi, int max_ticks);
// "1,234,567".
GRASPSCOPE_OVERLAYS_INTERNAL std::string format_count(std::int64_t count);

// numpy.histogram's bins: value v is in bin i when edges[i] <= v < edges[i + 1], the last bin
// closed; values outside the edges (and NaN) are in none.
GRASPSCOPE_OVERLAYS_INTERNAL std::vector<double> histogram_counts(std::span<const double> values,
                                                                  std::span<const double> edges);
// bins + 1 edges
GRASPSCOPE_OVERLAYS_INTERNAL std::vector<double> linear_edges(double lo, double hi, int bins);
// Geometric; 0 < lo.
GRASPSCOPE_OVERLAYS_INTERNAL std::vector<double> log_edges(double lo, double hi, int bins);

class GRASPSCOPE_OVERLAYS_INTERNAL Axes {
 public:
  // The axes may use frame, its labels included (default: the whole canvas). The canvas must
  // outlive the axes.
  explicit Axes(Canvas& canvas);
  Axes(Canvas& canvas, Rect frame);
  void set_frame(Rect frame) { frame_ = frame; }

  void set_title(std::string title) { title_ = std::move(title); }
  void set_x_label(std::string label) { x_label_ = std::move(label); }
  void set_y_label(std::string label) { y_label_ = std::move(label); }
  void set_panel_letter(std::string letter) { letter_ = std::move(letter); }  // drawn "(A)"
  void set_x_scale(Scale scale) { x_scale_ = scale; }
  void set_y_scale(Scale scale) { y_scale_ = scale; }
  // Fixed limits instead of the content's range (padded); lo < hi, both > 0 on a log axis.
  void set_x_limits(double lo, double hi);
  void set_y_limits(double lo, double hi);
  void set_x_tick_labels(bool shown) { x_tick_labels_ = shown; }  // off: panels sharing x
  void set_y_grid(bool shown) { y_grid_ = shown; }                // light lines; on by default
  void set_y_integer(bool integer) { y_integer_ = integer; }  // counts: no ticks between integers
  void set_legend(LegendPlace place) { legend_place_ = place; }
  // The text sizes in proportion, the smallest (line labels, 9 pt) at smallest_pt: tick labels
  // 10, axis labels 11, title 12, legend 9.5 and panel letter 13 pt at 9. 0: matplotlib's sizes.
  void set_smallest_text(double smallest_pt) {
    text_scale_ = smallest_pt > 0 ? smallest_pt / 9 : 1;
  }

  void add_bars(Bars bars);
  void add_vline(VLine line);
  // Categories at x = 0, 1, ... named by their tick labels (slanted when they do not fit); each
  // series gets one bar per category, the series side by side within 0.8 of a category.
  void add_grouped_bars(std::vector<std::string> categories, std::vector<BarSeries> series);
  void add_legend_text(std::string text);  // a legend line without a swatch, e.g. a count
  void add_curve(Curve curve);

  // The layout for the content added so far, in canvas points: the room around the plot area
  // that tick labels, axis labels, title and letter need, and the plot area within the frame.
  Margins required_margins() const;
  void set_min_margins(Margins margins) { min_margins_ = margins; }  // for aligning panels
  Rect plot_area() const;
  // The smallest plot area, points, that holds the legend and the line labels inside it and
  // the title over it (with the margins: the smallest frame that holds all the text).
  std::pair<double, double> min_plot_size() const;
  std::pair<double, double> x_limits() const;
  std::pair<double, double> y_limits() const;
  std::vector<Tick> x_ticks() const;
  std::vector<Tick> y_ticks() const;
  double x_to_pt(double x) const;  // data -> canvas points
  double y_to_pt(double y) const;

  // Draws everything, and marks the plot area as a panel (named by the title, else the y label)
  // and the legend as a legend of the page's layout.
  void draw() const;

 private:
  struct Layout;
  struct LegendEntry {
    enum Kind { kSwatch, kLine, kText } kind = kText;
    std::string text;
    Rgb color;
    LineStyle style = LineStyle::kSolid;
    double width_pt = 1.0;
  };
  Layout layout() const;
  void make_arrow_room(Layout& l) const;
  double letter_clearance(const Layout& l) const;
  std::vector<std::string> title_lines(const Layout& l) const;
  std::pair<double, double> legend_size() const;  // points; 0 x 0 without a legend
  double font(double base_pt) const { return base_pt * text_scale_; }
  // The tallest bar (any series) under data x, or the baseline.
  double bar_top_at(double x) const;
  std::pair<double, double> content_x() const;
  std::pair<double, double> content_y() const;
  std::vector<Rect> data_rects(const Layout& l) const;  // bars and lines, in points
  std::vector<std::pair<std::size_t, Rect>> line_label_boxes(const Layout& l) const;
  void place_legend(Layout& l) const;
  // draw()'s parts, in the order it draws them: the grid under the data, the labels over it.
  void draw_grid(const Layout& l) const;
  void draw_data(const Layout& l) const;
  void draw_curve(const Layout& l, const Curve& curve) const;
  void draw_line_labels(const Layout& l) const;
  void draw_spines_and_ticks(const Layout& l) const;
  void draw_labels(const Layout& l) const;
  void draw_legend(const Layout& l) const;

  Canvas* canvas_;
  Rect frame_;
  std::string title_, x_label_, y_label_, letter_;
  Scale x_scale_ = Scale::kLinear, y_scale_ = Scale::kLinear;
  bool x_fixed_ = false, y_fixed_ = false;
  std::pair<double, double> x_limits_{0, 1}, y_limits_{0, 1};
  bool x_tick_labels_ = true, y_grid_ = true, y_integer_ = false;
  LegendPlace legend_place_ = LegendPlace::kBest;
  double text_scale_ = 1;
  Margins min_margins_;
  std::vector<Bars> bars_;
  std::vector<VLine> vlines_;
  std::vector<std::string> categories_;
  std::vector<BarSeries> series_;
  std::vector<Curve> curves_;
  std::vector<LegendEntry> legend_;  // in the order added
};

// A vertical colour bar in bar (points), marked on the page as the colour bar: the map from lo
// (bottom) to hi (top), 1-2-5 ticks on its right (as many as its height holds, 6 at most)
// labelled in 9 pt, and label along its right side in 10 pt, reading upwards (wrap_label: wrapped
// onto more lines where it is longer than the bar). font_pt > 0: ticks and label in font_pt.
// Needs about 45 pt right of the bar (colorbar_labels_box says how much).
void draw_colorbar(Canvas& canvas, const Rect& bar, const Colormap& map, double lo, double hi,
                   const std::string& label, double font_pt = 0, bool wrap_label = false);
// What draw_colorbar draws right of bar: its ticks, their labels and its label, in points.
GRASPSCOPE_OVERLAYS_INTERNAL Rect colorbar_labels_box(const Rect& bar, double lo, double hi,
                                                      const std::string& label, double font_pt = 0,
                                                      bool wrap_label = false);

// Sets the frames of panels stacked top to bottom in area, gap points apart, so that their plot
// areas share one left and right edge and have heights in proportion to weights (empty: equal).
// Call after adding the panels' content.
GRASPSCOPE_OVERLAYS_INTERNAL void stack_vertically(std::span<Axes* const> panels, Rect area,
                                                   double gap_pt = 0,
                                                   std::span<const double> weights = {});

// The smallest page, points, that holds panels stacked as stack_vertically(panels, page, gap_pt,
// weights) stacks them, each with the room its text needs (Axes::min_plot_size) and a few points
// to spare. Call after adding the panels' content and stacking them on the own page.
GRASPSCOPE_OVERLAYS_INTERNAL PageSize stacked_min_page(std::span<Axes* const> panels, double gap_pt,
                                                       std::span<const double> weights = {});

struct ChartPage {  // inches
  double width_in = 0, height_in = 0;
};
// A chart's page at size (figure_size.hpp: W or W,H inches): as wide as W and as high as H, or in
// own's proportions without H, and never smaller than least (points; a size that is becomes the
// Error of fit_to_size naming the smallest size that holds it). Empty size: own.
GRASPSCOPE_OVERLAYS_INTERNAL ChartPage fit_chart_page(std::span<const double> size, ChartPage own,
                                                      PageSize least, double dpi);

// Writes the one chart build(canvas) makes onto out at size (as fit_chart_page; the chart is
// built once on a canvas that is never saved to measure it, then on out's) at dpi.
GRASPSCOPE_OVERLAYS_INTERNAL void write_single_chart(const std::filesystem::path& out,
                                                     ChartPage own, std::span<const double> size,
                                                     double dpi,
                                                     const std::function<Axes(Canvas&)>& build);

}  // namespace graspscope::overlays
