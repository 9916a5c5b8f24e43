// graspscope batch BATCH.yaml --out DIR: every item of a batch file (objects x poses x scorers x
// seeds, audits, confusions) in its own folder, on all cores or as a Slurm array, resumable, with
// one report; `batch report DIR` rebuilds the report from the folder alone.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "asset_dir.hpp"
#include "commands.hpp"
#include "graspscope/batch/batch_runner.hpp"
#include "graspscope/batch/batch_spec.hpp"
#include "graspscope/batch/batch_summary.hpp"
#include "graspscope/batch/slurm_submission.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/progress.hpp"
#include "shared_options.hpp"

namespace graspscope::app {
namespace fs = std::filesystem;
namespace {

struct BatchOptions {
  std::string file, out, report_dir;
  std::optional<Shard> shard;
  int jobs = 0, threads = 0;
  bool dry_run = false, json = false, defaults = false, slurm = false;
  batch::SlurmOptions slurm_options;
};

fs::path own_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw RunError("cannot find graspscope's own executable (/proc/self/exe)");
  return self;
}

int cores() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

std::string report_path(const batch::BatchFolder& folder) {
  return (folder.dir / "index.html").string();
}

int print_dry_run(const std::vector<batch::BatchItem>& items, const batch::BatchFolder& folder,
                  const Shard& shard, bool json) {
  nlohmann::json listed = nlohmann::json::array();
  for (std::size_t i = shard.first(items.size()); i < shard.last(items.size()); ++i) {
    const bool complete = batch::item_complete(items[i], folder);
    if (json) {
      listed.push_back(
          {{"id", items[i].id}, {"item", batch::describe_item(items[i])}, {"complete", complete}});
    } else {
      std::printf("%s  %-8s %s\n", items[i].id.c_str(), complete ? "complete" : "to run",
                  batch::describe_item(items[i]).c_str());
    }
  }
  if (json)
    std::cout << nlohmann::json{{"out", folder.dir.string()}, {"items", listed}}.dump(2) << "\n";
  return 0;
}

int run_on_slurm(const std::vector<batch::BatchItem>& items, const batch::BatchFolder& folder,
                 BatchOptions& o) {
  o.slurm_options.executable = own_executable();
  o.slurm_options.batch_file = fs::absolute(o.file).lexically_normal();
  o.slurm_options.dry_run = o.dry_run;
  const batch::SlurmSubmission s = batch::submit_to_slurm(items, folder, o.slurm_options);
  if (o.json) {
    std::cout << nlohmann::json{{"out", folder.dir.string()},
                                {"array_script", s.array_script.string()},
                                {"merge_script", s.merge_script.string()},
                                {"shards", s.shards},
                                {"submitted", s.submitted},
                                {"array", s.array_spec},
                                {"array_job", s.array_job},
                                {"merge_job", s.merge_job},
                                {"report", report_path(folder)}}
                     .dump(2)
              << "\n";
  }
  if (s.submitted.empty()) {
    batch::write_batch_folder_report(folder, own_executable());
    if (!o.json)
      std::printf("every item is complete: nothing to submit; report: %s\n",
                  report_path(folder).c_str());
    return 0;
  }
  if (o.json) return 0;
  if (o.dry_run) {
    std::printf("# %s (submit with: sbatch --array=%s %s)\n", s.array_script.c_str(),
                s.array_spec.c_str(), s.array_script.c_str());
    std::fputs(read_file(s.array_script).c_str(), stdout);
    std::printf("\n# %s (submit with: sbatch --dependency=afterany:ARRAY_JOB %s)\n",
                s.merge_script.c_str(), s.merge_script.c_str());
    std::fputs(read_file(s.merge_script).c_str(), stdout);
    return 0;
  }
  std::printf("submitted %zu of %zu shards as array job %s (--array=%s) and the report as job %s\n",
              s.submitted.size(), s.shards, s.array_job.c_str(), s.array_spec.c_str(),
              s.merge_job.c_str());
  std::printf("follow it:  squeue -j %s,%s\n", s.array_job.c_str(), s.merge_job.c_str());
  std::printf("task logs:  %s/array_%s_*.out\n", s.log_folder.c_str(), s.array_job.c_str());
  std::printf("report:     %s (when job %s ends)\n", report_path(folder).c_str(),
              s.merge_job.c_str());
  std::printf(
      "after failed or killed tasks, run the same command again: it submits only the "
      "shards with missing items\n");
  return 0;
}

int run_batch(BatchOptions& o) {
  const batch::BatchSpec spec = batch::read_batch_file(o.file);
  const batch::BatchFolder folder{fs::absolute(o.out).lexically_normal()};
  const Shard shard = o.shard.value_or(Shard{});
  if (o.slurm && o.shard) throw Error("--slurm and --shard: choose one");
  if (o.dry_run && !o.slurm) {
    return print_dry_run(spec.items, folder, shard, o.json);
  }
  batch::write_plan(spec, folder);
  if (o.slurm) return run_on_slurm(spec.items, folder, o);
  batch::RunnerOptions runner;
  runner.executable = own_executable();
  runner.shard = shard;
  runner.jobs = o.jobs > 0 ? o.jobs : cores();
  runner.threads_per_item = o.threads > 0 ? o.threads : std::max(1, cores() / runner.jobs);
  runner.progress_bar = Progress::stderr_is_terminal();
  const batch::RunnerSummary summary = batch::run_items(spec.items, folder, runner);
  // One shard of several leaves the report to the merge (`batch report`).
  const bool whole = !o.shard;
  if (whole) batch::write_batch_folder_report(folder, own_executable());
  if (o.json) {
    std::cout << nlohmann::json{{"out", folder.dir.string()},
                                {"shard", shard.text()},
                                {"items", summary.items},
                                {"skipped", summary.skipped},
                                {"done", summary.done},
                                {"failed", summary.failed},
                                {"report",
                                 whole ? nlohmann::json(report_path(folder)) : nlohmann::json()}}
                     .dump(2)
              << "\n";
  } else {
    std::fprintf(stderr,
                 "graspscope: batch: %zu items: %zu run now, %zu complete before, %zu failed\n",
                 summary.items, summary.done, summary.skipped, summary.failed);
    if (whole) std::cout << report_path(folder) << "\n";
  }
  return summary.failed > 0 ? 1 : 0;
}

}  // namespace

void add_batch_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<BatchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "batch",
      "Run a batch file (docs/batch.md; `graspscope batch --defaults` prints an example): every "
      "object x stable pose x scorer x seed through one session, and lists of audits and "
      "confusions, each item into DIR/items/ID, in parallel processes or as a Slurm array. A "
      "rerun skips complete items; a failed item is recorded and the rest go on. Writes "
      "DIR/index.html, summary.csv and summary.json, and prints the report's path. Exit 0 when "
      "every item succeeded, 1 when some failed, 2 for a bad batch file.");
  cmd->add_option("batch", o->file, "The batch .yaml");
  cmd->add_option("--out", o->out, "The batch folder (created if missing)")
      ->check(non_empty_path());
  cmd->add_option("--jobs", o->jobs, "Items at once, each a process (default: the cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--threads", o->threads,
                  "Threads of each item (default: the cores / --jobs); the results are the same "
                  "for any number")
      ->check(CLI::Range(1, 1024));
  add_shard_option(*cmd, o->shard,
                   "Run only part I of N of the items (from 0): a Slurm array task's part; the "
                   "report is left to `batch report`");
  cmd->add_flag("--dry-run", o->dry_run,
                "List the items and whether each is complete, run nothing; with --slurm, write "
                "and print the scripts without submitting");
  cmd->add_flag("--slurm", o->slurm,
                "Submit the items as a Slurm array (DIR/slurm/array.sbatch) and the report as a "
                "job after it (merge.sbatch)");
  cmd->add_option("--shards", o->slurm_options.shards,
                  "Slurm: the array's tasks N (default: one per item, at most 1000)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--partition", o->slurm_options.partition, "Slurm: the partition");
  cmd->add_option("--time", o->slurm_options.time, "Slurm: each task's time limit (e.g. 1:00:00)");
  cmd->add_option("--cpus-per-task", o->slurm_options.cpus_per_task,
                  "Slurm: cores of each task, its items at once")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--max-parallel", o->slurm_options.max_parallel,
                  "Slurm: tasks at once (the array's %K; default: no limit)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--sbatch-arg", o->slurm_options.sbatch_args,
                  "Slurm: one more sbatch option for both scripts, e.g. --sbatch-arg=--mem=4G "
                  "(repeat for more)")
      ->allow_extra_args(false);
  cmd->add_flag("--defaults", o->defaults, "Print a commented example batch file of every key");
  add_json_flag(*cmd, o->json);

  CLI::App* report = cmd->add_subcommand(
      "report",
      "Rebuild a batch's report (index.html, summary.csv, summary.json, figures) from its folder "
      "alone: the plan and each item's folder. The same items give the same bytes.");
  report->add_option("dir", o->report_dir, "The batch folder")->required();

  cmd->callback([o, cmd, report, &action] {
    action = [o, report] {
      if (report->parsed()) {
        const batch::BatchFolder folder{fs::absolute(o->report_dir).lexically_normal()};
        batch::write_batch_folder_report(folder, own_executable());
        std::cout << report_path(folder) << "\n";
        return 0;
      }
      if (o->defaults) {
        std::cout << batch::batch_defaults_yaml(asset_dir());
        return 0;
      }
      if (o->file.empty()) throw Error("batch: give a batch file (or --defaults)");
      if (o->out.empty()) throw Error("--out: the batch folder is required");
      return run_batch(*o);
    };
  });
}

}  // namespace graspscope::app
