// The output folder of `audit`: audit.json (schema graspscope.audit/1), the figures (the metric
// histogram with the threshold, thesis Figure 3.3; with each method's edges, Figure 3.8; class
// counts per method; random samples per class, Figure 4.3's kind), report.html embedding them, and
// optionally label shards beside the dataset (tensors/binned_<method>_NNNNN.npz, int32 arr_0).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/core/manifest.hpp"
#include "graspscope/export/export.hpp"
#include "graspscope/sessions/dataset_audit.hpp"

namespace graspscope::exporting {

GRASPSCOPE_EXPORT_API nlohmann::json audit_json(const sessions::AuditResult& audit,
                                                const sessions::AuditOptions& options,
                                                const std::filesystem::path& dataset);

// Writes label shards of options.bins.method for every good shard; returns their paths.
GRASPSCOPE_EXPORT_API std::vector<std::filesystem::path> write_label_shards(
    const sessions::AuditResult& audit, const sessions::AuditOptions& options,
    const std::filesystem::path& dataset);

// audit.json, the figures and report.html into out; labels lists written label shards.
GRASPSCOPE_EXPORT_API void write_audit_folder(const sessions::AuditResult& audit,
                                              const sessions::AuditOptions& options,
                                              const std::filesystem::path& dataset,
                                              const std::vector<std::filesystem::path>& labels,
                                              const std::filesystem::path& out, Manifest& manifest);

// The file name of a method's label shards: binned_jenks_normalised for jenks-normalised.
GRASPSCOPE_EXPORT_API std::string label_field(sessions::BinMethod method);

}  // namespace graspscope::exporting
