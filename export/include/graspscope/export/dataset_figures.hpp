// The figures of a dataset audit and of a confusion, drawn from audit.json and metrics.json
// (in memory as `audit` and `confusion` write them, or read back from their folders): one place
// that knows each kind, for those commands and `graspscope figure`, so that a figure redrawn
// with the same style is the same bytes.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/export/export.hpp"
#include "graspscope/export/figure_style.hpp"

namespace graspscope::exporting {

// histogram (the metric with the threshold arrow, thesis Figure 3.3), edges (each binning
// method's edges over it, Figure 3.8), counts (grasps per class of each method), samples (random
// crops of each class, from the dataset audit.json names): from audit.json. confusion (the
// annotated matrices, Figure 4.11) and differences (predicted - true bin): from metrics.json.
enum class DatasetFigure { kHistogram, kEdges, kCounts, kSamples, kConfusion, kDifferences };
GRASPSCOPE_EXPORT_API const char* dataset_figure_name(DatasetFigure figure);
// nullopt for a name that is none of them (a session's figure).
GRASPSCOPE_EXPORT_API std::optional<DatasetFigure> find_dataset_figure(const std::string& name);
GRASPSCOPE_EXPORT_API bool is_audit_figure(DatasetFigure figure);  // else of metrics.json

// The class samples' images as the audit picked them: per class of audit["class_samples"], one
// float32 crop per sample, in its order.
using ClassSampleImages = std::vector<std::vector<cv::Mat>>;

// Reads the images of audit["class_samples"] from the dataset audit.json names. Error naming
// source when audit.json has no class samples, and naming the dataset when it is not there or
// lacks the shards or rows.
GRASPSCOPE_EXPORT_API ClassSampleImages
read_class_sample_images(const nlohmann::json& audit, const std::filesystem::path& source);

// One figure of audit.json (audit) or metrics.json (metrics), PNG, SVG or PDF by out's
// extension. images: the class samples' (kSamples only; read from the dataset when null).
// Error naming source where the file lacks what the figure needs, naming out for an unknown
// extension, and "size: ..." where the size cannot hold the figure's text.
GRASPSCOPE_EXPORT_API void write_dataset_figure(DatasetFigure figure, const nlohmann::json& saved,
                                                const std::filesystem::path& source,
                                                const FigureStyle& style,
                                                const std::filesystem::path& out,
                                                const ClassSampleImages* images = nullptr);

// Reads in (audit.json or metrics.json, or the folder holding it) and draws the figure. Error
// naming the file when it is not the kind the figure is drawn from.
GRASPSCOPE_EXPORT_API void redraw_dataset_figure(DatasetFigure figure,
                                                 const std::filesystem::path& in,
                                                 const FigureStyle& style,
                                                 const std::filesystem::path& out);

}  // namespace graspscope::exporting
