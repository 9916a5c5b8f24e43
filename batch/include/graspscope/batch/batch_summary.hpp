// The batch's report from its folder alone: each planned item's state (done, failed, not run)
// and what its own folder says (best grasp, elites, metrics, seconds), written through export as
// index.html, summary.csv, summary.json and the figures across items.
#pragma once

#include "graspscope/batch/batch_folder.hpp"
#include "graspscope/batch/export.hpp"
#include "graspscope/export/batch_report.hpp"

namespace graspscope::batch {

GRASPSCOPE_BATCH_API exporting::BatchReport collect_batch_report(const BatchFolder& folder);

// collect_batch_report, written into the batch folder with its manifest.json.
GRASPSCOPE_BATCH_API void write_batch_folder_report(const BatchFolder& folder);

}  // namespace graspscope::batch
