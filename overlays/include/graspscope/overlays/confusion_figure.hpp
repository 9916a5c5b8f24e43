// Confusion-matrix figures for binned grasp-quality models (thesis Figure 4.11): an annotated
// heatmap per model (count and row percentage in each cell, coloured by the share of the true
// bin), one colour scale and colour bar shared by models drawn side by side, a title with
// accuracy, MAE and QWK; and the spread of predicted - true as bars. PNG, SVG or PDF by the
// file's extension.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/overlays/export.hpp"

namespace graspscope::overlays {

struct ConfusionPanel {
  std::string name;                              // the model's name; may be empty
  std::vector<std::vector<std::size_t>> counts;  // [true][predicted], K x K
  // nullopt where the metric is 0/0 (e.g. QWK of two raters constant at one class): the title
  // says "undefined" rather than a number that looks measured.
  std::optional<double> accuracy;
  std::optional<double> mae;
  std::optional<double> qwk;
};

struct ConfusionFigureOptions {
  std::vector<std::string> class_names;  // K tick labels; empty: 0.0, 0.2, ..., 1.0
  std::string colormap = "viridis";
  double panel_width_in = 5.0;  // per model; the height follows
  double dpi = 100;
  // W or W,H inches (figure_size.hpp): the models side by side where their cells then hold
  // their text, else in rows; empty: panel_width_in a model.
  std::vector<double> size;
  double font_pt = 0;  // the smallest text (the cells'), points; 0: the figure's own sizes
};

// Error naming out for an unknown extension, panels of other sizes, or no panel; "size: ..."
// naming the smallest size that holds the text where the size cannot.
GRASPSCOPE_OVERLAYS_API void write_confusion_figure(const std::vector<ConfusionPanel>& panels,
                                                    const ConfusionFigureOptions& options,
                                                    const std::filesystem::path& out);

struct DifferenceSeries {
  std::string name;
  std::vector<double> counts;  // samples by predicted - true, from -(K-1) to K-1
};

struct DifferenceFigureOptions {
  double dpi = 100;
  std::vector<double> size;  // as ConfusionFigureOptions's; empty: 6.4 x 4 in
  double font_pt = 0;
};

// Error naming out for an unknown extension, no series or series of other lengths; "size: ..."
// where the size cannot hold the text.
GRASPSCOPE_OVERLAYS_API void write_difference_figure(const std::vector<DifferenceSeries>& series,
                                                     const DifferenceFigureOptions& options,
                                                     const std::filesystem::path& out);

}  // namespace graspscope::overlays
