// A binning as JSON, for `bins --json` and audit.json: {"method", "classes", "edges",
// "counts", "means" (null for an empty class), "wss", "gvf", "class_values", "nonfinite"}, and
// edge stability as {"tolerance", "share_near_edges", "bootstraps", "sample_size",
// "label_change", "label_change_max"}.
#pragma once

#include <nlohmann/json.hpp>

#include "graspscope/sessions/quality_bins.hpp"

namespace graspscope::exporting {

nlohmann::json binning_json(const sessions::Binning& binning);
nlohmann::json edge_stability_json(const sessions::EdgeStability& stability);

}  // namespace graspscope::exporting
