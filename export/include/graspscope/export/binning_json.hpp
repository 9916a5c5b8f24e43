// A binning as JSON, for `bins --json` and audit.json: {"method", "classes", "edges",
// "counts", "means" (null for an empty class), "wss", "gvf", "class_values", "nonfinite",
// "classes_possible", "warnings"}, and
// edge stability as {"tolerance", "share_near_edges", "bootstraps", "sample_size",
// "label_change", "label_change_max"}.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "graspscope/export/export.hpp"
#include "graspscope/sessions/quality_bins.hpp"

namespace graspscope::exporting {

GRASPSCOPE_EXPORT_API nlohmann::json binning_json(const sessions::Binning& binning);
GRASPSCOPE_EXPORT_API nlohmann::json edge_stability_json(const sessions::EdgeStability& stability);

// The edges of a saved binning, for `score --bins-file`: the output of `bins --json`, or an
// audit.json (its labels method's edges). Error naming the file when it is neither, is the
// threshold method's, or its edges are not strictly ascending positive numbers.
GRASPSCOPE_EXPORT_API sessions::MetricBins read_metric_bins(const std::filesystem::path& path);

}  // namespace graspscope::exporting
