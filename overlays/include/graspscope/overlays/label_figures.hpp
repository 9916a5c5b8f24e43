// The dataset audit's label figures: the histogram of a grasp metric with the success threshold
// and each binning method's class edges (thesis Figures 3.3 and 3.8), and the grasps per quality
// class of each method as grouped bars. Written as PNG, SVG or PDF by the file's extension, at
// their own size or fitted to a paper's (figure_size.hpp) with their text at a font size.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/overlays/export.hpp"

namespace graspscope::overlays {

// Colours: the histogram is tab10 C0 (blue); method i of either figure is tab10 C(i + 1), so a
// method keeps its colour across the audit's figures when both list the methods in one order.

struct EdgeSet {
  std::string method;         // "percentile", "log", "jenks", ... : heads its panel
  std::vector<double> edges;  // class boundaries in metric units, ascending
};

// A metric's histogram as numpy.histogram bins it: bins + 1 edges, linearly or (log_x)
// geometrically spaced over the range of the values that can be placed, and their counts.
struct MetricBins {
  std::vector<double> edges;   // ascending
  std::vector<double> counts;  // edges.size() - 1, whole numbers
  std::uint64_t unplaced = 0;  // values a log x axis cannot place (<= 0), in no bin
};

// Error "<what>: ..." when values is empty or holds a non-finite value, bins < 1, or (log_x) no
// value is > 0. A range that is one point is widened (by 10 % of it, or 0.5 around 0; halved and
// doubled on a log axis).
GRASPSCOPE_OVERLAYS_API MetricBins metric_bins(const std::vector<double>& values, int bins,
                                               bool log_x, const std::string& what);

struct MetricHistogram {
  std::string metric = "robust epsilon";  // named in the title and the x axis label
  std::string units;                      // the x label's "(units)" when not empty
  MetricBins bins;                        // of the grasps not in collision (metric_bins)
  std::uint64_t collisions = 0;           // grasps in collision (metric 0), not in the bins
  // Dex-Net's success threshold, marked by an arrow down to the bars (thesis Figure 3.3).
  std::optional<double> threshold = 0.002;
  // One panel per method below the histogram, sharing its x axis: each panel shows the same
  // histogram in grey with the method's edges in its colour. Stacked panels keep 4-5 methods
  // apart where edges of one colour each in a single panel would interleave and hide each other.
  std::vector<EdgeSet> edge_sets;
  bool log_x = false;  // as the bins were made
  bool log_y = false;  // for long-tailed counts
  std::string title;   // empty: "<metric> of N grasps" with N counting the collisions
  double width_in = 6.4;
  double height_in = 0;  // 0: 4.8 in alone, plus 1.3 in for each edge set panel
  // The page as wide as size[0] inches and, given, as high as size[1] (else in the figure's own
  // proportions), and no smaller than its text needs; empty: width_in x height_in.
  std::vector<double> size;
  double font_pt = 0;  // the smallest text, points; 0: matplotlib's sizes
  double dpi = 100;
};

// Error naming out when the bins are not as metric_bins makes them, an edge set has a
// non-finite or descending edge, the extension is not .png, .svg or .pdf, or "size: ..." (the
// smallest size that holds the text) where the size cannot hold the figure's text.
GRASPSCOPE_OVERLAYS_API void write_metric_histogram(const MetricHistogram& histogram,
                                                    const std::filesystem::path& out);

struct MethodCounts {
  std::string method;                 // the legend entry
  std::vector<std::uint64_t> counts;  // grasps in each class, class 0 first
};

struct ClassCounts {
  // Tick label of each class; empty: "0 (collision)", "1", "2", ... Thesis-style class values
  // come from class_value_labels().
  std::vector<std::string> classes;
  std::vector<MethodCounts> methods;  // one bar colour each, side by side within a class
  std::string title = "grasps per quality class";
  std::string x_label = "class";
  bool log_y = false;  // when collisions dwarf the other classes
  double width_in = 6.4, height_in = 4.8, dpi = 100;
  std::vector<double> size;  // as MetricHistogram's
  double font_pt = 0;
};

// "0.0 (collision)", "0.2", ..., "1.0": class k of K as its value k / (K - 1).
GRASPSCOPE_OVERLAYS_API std::vector<std::string> class_value_labels(int classes);

// Error naming out when there are no methods, a method's counts do not have one entry per class,
// the extension is not .png, .svg or .pdf, or the size cannot hold the text ("size: ...").
GRASPSCOPE_OVERLAYS_API void write_class_counts(const ClassCounts& counts,
                                                const std::filesystem::path& out);

}  // namespace graspscope::overlays
