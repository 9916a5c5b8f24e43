// A batch's report, from its items' folders: index.html (one self-contained page: a sortable,
// filterable table of the items with thumbnails linking to each item's own report, the figures
// across items, the models' metrics and the failures), summary.csv and summary.json
// (graspscope.batch/1). The same rows give the same bytes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/core/manifest.hpp"
#include "graspscope/export/export.hpp"

namespace graspscope::exporting {

inline constexpr const char* kBatchSchema = "graspscope.batch/1";

// One item of the batch as its folder left it.
struct BatchRow {
  std::string id;
  std::string kind;  // session, audit, confusion
  std::string object, scorer;
  std::string description;  // "box, pose 0, analytic, seed 1"
  std::optional<int> pose;
  std::optional<std::uint64_t> seed;
  std::string state;              // done, failed, missing
  std::filesystem::path folder;   // the item's folder, relative to the batch folder
  std::optional<double> seconds;  // the item's own timings (done) or the runner's (failed)
  std::vector<std::string> warnings;
  std::string failure;           // failed: the item's one-line reason
  std::optional<int> exit_code;  // failed: 2 bad input, 1 a failed stage, 128 + N a signal
  // A session: the best grasp's expected quality and most likely class, the mean E of each
  // iteration's elites (iteration 0: the seeds), the seeds sampled.
  std::optional<double> best_expected;
  std::optional<int> best_class;
  std::vector<double> elite_expected;
  std::optional<std::size_t> grasps_sampled;
  // A confusion: the model's metrics.
  std::optional<double> accuracy, mae, off_by_one, qwk;
  std::optional<std::size_t> samples;
  // An audit: datapoints, damaged shards, positives.
  std::optional<std::uint64_t> datapoints, damaged_shards, positives;
  // Figures of the item (relative to the batch folder) the report shows: a session's grasps
  // figure as a thumbnail, a confusion's matrix.
  std::filesystem::path thumbnail, figure;
};

struct BatchReport {
  std::string title;           // the batch file's name
  std::vector<BatchRow> rows;  // in the plan's order
};

// Writes index.html, summary.csv, summary.json and, with session items, the figures across items
// into dir, each atomically, and adds them to manifest: best_expected.png (the best E of every
// item, a box and strip per scorer) and final_grasps.png (one row per object and pose, one
// column per scorer: the best grasp of its first seed on its depth image). Error naming a
// finished item's file that cannot be read.
GRASPSCOPE_EXPORT_API void write_batch_report(const BatchReport& report,
                                              const std::filesystem::path& dir, Manifest& manifest);

}  // namespace graspscope::exporting
