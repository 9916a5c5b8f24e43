// A batch on Slurm: DIR/slurm/array.sbatch (an array job, task I running `graspscope batch FILE
// --out DIR --shard I/N`) and DIR/slurm/merge.sbatch (`graspscope batch report DIR`, after the
// whole array with --dependency=afterany), submitted with sbatch. A rerun submits only the
// shards that still have items to run.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "graspscope/batch/batch_folder.hpp"
#include "graspscope/batch/export.hpp"

namespace graspscope::batch {

struct SlurmOptions {
  std::filesystem::path executable;  // the graspscope the tasks run (a path the nodes see)
  std::filesystem::path batch_file;
  std::size_t shards = 0;  // N; 0: one shard per item, at most kMaxArrayTasks
  int cpus_per_task = 1;   // each task's --jobs
  int max_parallel = 0;    // tasks at once (the array's %K); 0: no limit
  std::string partition;   // empty: the cluster's default
  std::string time;        // each task's limit (sbatch --time); empty: the partition's
  std::vector<std::string> sbatch_args;  // more #SBATCH lines, each an sbatch option
  bool dry_run = false;                  // write and print the scripts, submit nothing
};

// Slurm's default MaxArraySize is 1001 (indices 0..1000).
inline constexpr std::size_t kMaxArrayTasks = 1000;

struct SlurmSubmission {
  std::filesystem::path array_script, merge_script, log_folder;
  std::size_t shards = 0;              // N
  std::vector<std::size_t> submitted;  // the shard indices of the array (missing items)
  std::string array_spec;              // sbatch --array=...
  std::string array_job, merge_job;    // job ids; empty with dry_run or nothing to run
};

// Writes the scripts and (unless dry_run) submits the shards with missing items and the merge
// job. RunError with sbatch's message when sbatch is missing or refuses.
GRASPSCOPE_BATCH_API SlurmSubmission submit_to_slurm(const std::vector<BatchItem>& items,
                                                     const BatchFolder& folder,
                                                     const SlurmOptions& options);

// "0-3,5,7-9": indices (ascending) as sbatch --array takes them.
GRASPSCOPE_BATCH_API std::string array_indices(const std::vector<std::size_t>& indices);

}  // namespace graspscope::batch
