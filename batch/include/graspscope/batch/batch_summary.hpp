// The batch's report from its folder alone: each planned item's state (done, failed, not run)
// and what its own folder says (best grasp, elites, metrics, seconds), audits in parts joined,
// written through export as index.html, summary.csv, summary.json and the figures across items.
#pragma once

#include "graspscope/batch/batch_folder.hpp"
#include "graspscope/batch/export.hpp"
#include "graspscope/export/batch_report.hpp"

namespace graspscope::batch {

// An audit in parts is joined first, once all its parts are complete, by `executable audit
// merge` into merged/GROUP (a failed merge is recorded as the audit's failure).
GRASPSCOPE_BATCH_API exporting::BatchReport collect_batch_report(
    const BatchFolder& folder, const std::filesystem::path& executable);

// collect_batch_report, written into the batch folder with its manifest.json.
GRASPSCOPE_BATCH_API void write_batch_folder_report(const BatchFolder& folder,
                                                    const std::filesystem::path& executable);

}  // namespace graspscope::batch
