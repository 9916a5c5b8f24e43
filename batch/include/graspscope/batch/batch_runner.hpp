// The local runner: a batch's items (those of one shard) as child processes of graspscope
// itself, `jobs` at a time, each into its own folder. Items whose folder is complete are
// skipped, so a batch killed at any moment and run again ends as one run without the kill; a
// failing item is recorded and the others go on.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

#include "graspscope/batch/batch_folder.hpp"
#include "graspscope/batch/export.hpp"
#include "graspscope/core/shard.hpp"

namespace graspscope::batch {

struct RunnerOptions {
  std::filesystem::path executable;  // the graspscope to run items with
  Shard shard;                       // the part of the items to run
  int jobs = 1;                      // items at once
  int threads_per_item = 1;          // each item's --threads
  bool progress_bar = false;         // a redrawn line on a terminal; else a line per item
};

struct RunnerSummary {
  std::size_t items = 0;    // in the shard
  std::size_t skipped = 0;  // complete before this run
  std::size_t done = 0;     // completed by this run
  std::size_t failed = 0;
};

// Runs the shard's items of the plan in folder (write_plan first). Child processes die with the
// runner (a killed batch leaves no item running), and their stderr goes to logs/ID.log.
GRASPSCOPE_BATCH_API RunnerSummary run_items(const std::vector<BatchItem>& items,
                                             const BatchFolder& folder,
                                             const RunnerOptions& options);

// The items of shard that are not complete.
GRASPSCOPE_BATCH_API std::vector<std::size_t> missing_items(const std::vector<BatchItem>& items,
                                                            const BatchFolder& folder,
                                                            const Shard& shard);

}  // namespace graspscope::batch
