#include "graspscope/batch/slurm_submission.hpp"

#include <algorithm>

#include "child_process.hpp"
#include "graspscope/batch/batch_runner.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::batch {
namespace fs = std::filesystem;
namespace {

// 'text' for bash, with each ' written '\''.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// sbatch --parsable prints "ID" or "ID;CLUSTER".
std::string submit(const std::vector<std::string>& command) {
  const Captured c = run_captured(command, "is Slurm's client installed (slurm-client)?");
  std::string out = c.out;
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  if (!c.exited_with(0) || out.empty())
    throw RunError("sbatch refused the batch: " + (out.empty() ? std::string("no output") : out));
  const std::string id = out.substr(out.find_last_of('\n') + 1);
  return id.substr(0, id.find(';'));
}

std::string header(const std::string& name, const fs::path& log, int cpus, const SlurmOptions& o) {
  std::string text = "#!/bin/bash\n";
  text += "#SBATCH --job-name=" + name + "\n";
  text += "#SBATCH --output=" + log.string() + "\n";
  text += "#SBATCH --cpus-per-task=" + std::to_string(cpus) + "\n";
  if (!o.partition.empty()) text += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time.empty()) text += "#SBATCH --time=" + o.time + "\n";
  for (const auto& arg : o.sbatch_args) text += "#SBATCH " + arg + "\n";
  return text;
}

}  // namespace

std::string array_indices(const std::vector<std::size_t>& indices) {
  std::string text;
  for (std::size_t i = 0; i < indices.size();) {
    std::size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    text.append(text.empty() ? "" : ",").append(std::to_string(indices[i]));
    if (j > i) text.append("-").append(std::to_string(indices[j]));
    i = j + 1;
  }
  return text;
}

SlurmSubmission submit_to_slurm(const std::vector<BatchItem>& items, const BatchFolder& folder,
                                const SlurmOptions& o) {
  for (const auto& arg : o.sbatch_args)
    if (arg.find('\n') != std::string::npos || arg.rfind("-", 0) != 0)
      throw Error("--sbatch-arg: '" + arg + "' is not one sbatch option (e.g. --mem=4G)");
  SlurmSubmission s;
  s.shards = o.shards > 0 ? o.shards : std::clamp<std::size_t>(items.size(), 1, kMaxArrayTasks);
  if (s.shards > kMaxArrayTasks)
    throw Error("--shards: " + std::to_string(s.shards) +
                " array tasks; Slurm's default limit is " + std::to_string(kMaxArrayTasks));
  const fs::path dir = folder.dir / "slurm";
  s.log_folder = dir / "logs";
  create_output_folder(s.log_folder);
  s.array_script = dir / "array.sbatch";
  s.merge_script = dir / "merge.sbatch";
  // The shard count is written out, not $SLURM_ARRAY_TASK_COUNT: a rerun submits only some
  // indices, and each must still name its part of the same N. A task runs one item a CPU it was
  // given, each on one thread, so that it computes on its allocation and no more.
  std::string array =
      header("graspscope-batch", s.log_folder / "array_%A_%a.out", o.cpus_per_task, o);
  array += "# Task I of the array runs part I of " + std::to_string(s.shards) +
           " of the batch's items; items already complete are skipped.\n";
  array += "exec " + quoted(o.executable.string()) + " batch " + quoted(o.batch_file.string()) +
           " --out " + quoted(folder.dir.string()) + " --shard \"${SLURM_ARRAY_TASK_ID}/" +
           std::to_string(s.shards) + "\" --jobs " + std::to_string(o.cpus_per_task) +
           " --threads 1\n";
  std::string merge = header("graspscope-batch-report", s.log_folder / "merge_%j.out", 1, o);
  merge += "# After every task of the array, failed or not: the report of what is there.\n";
  merge += "exec " + quoted(o.executable.string()) + " batch report " +
           quoted(folder.dir.string()) + "\n";
  write_file_atomically(s.array_script, array);
  write_file_atomically(s.merge_script, merge);
  for (std::size_t shard = 0; shard < s.shards; ++shard)
    if (!missing_items(items, folder, Shard{shard, s.shards}).empty()) s.submitted.push_back(shard);
  s.array_spec = array_indices(s.submitted);
  if (o.max_parallel > 0 && !s.array_spec.empty())
    s.array_spec += "%" + std::to_string(o.max_parallel);
  if (o.dry_run || s.submitted.empty()) return s;
  s.array_job =
      submit({"sbatch", "--parsable", "--array=" + s.array_spec, s.array_script.string()});
  s.merge_job = submit(
      {"sbatch", "--parsable", "--dependency=afterany:" + s.array_job, s.merge_script.string()});
  return s;
}

}  // namespace graspscope::batch
