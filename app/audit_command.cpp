// graspscope audit DATASET: check a Dex-Net tensor dataset before training on it: fields,
// damage, collisions and positives, every binning method side by side with edge stability, a
// shuffle check, figures and a report; optionally label shards beside the dataset. A dataset too
// large for one process is audited in parts (--shard I/N --out PART, e.g. a Slurm array) that
// `audit merge` joins into the same audit.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/manifest.hpp"
#include "graspscope/core/progress.hpp"
#include "graspscope/export/audit_part.hpp"
#include "graspscope/export/audit_report.hpp"
#include "graspscope/sessions/dataset_audit.hpp"
#include "scene_options.hpp"
#include "shared_options.hpp"

namespace graspscope::app {
namespace {

struct AuditCommandOptions {
  std::string dataset, out;
  std::string method = "jenks-normalised";
  sessions::AuditOptions audit;
  std::optional<Shard> shard;
  bool write_labels = false;
  bool json = false;
};

struct MergeCommandOptions {
  std::vector<std::string> parts;
  std::string out;
  bool write_labels = false;
  bool json = false;
};

// What `audit` and `audit merge` do with the audit: warnings, label shards, the folder, and
// audit.json or a summary on stdout.
int report(const sessions::AuditResult& audit, const sessions::AuditOptions& options,
           const std::filesystem::path& dataset, bool write_labels, const std::string& out,
           Manifest manifest, bool json) {
  for (const auto& m : audit.methods)
    for (const std::string& w : m.binning.warnings)
      std::cerr << "graspscope: warning: " << w << "\n";
  std::vector<std::filesystem::path> labels;
  if (write_labels) labels = exporting::write_label_shards(audit, options, dataset);
  if (!out.empty()) {
    exporting::write_audit_folder(audit, options, dataset, labels, out, manifest);
    manifest.write(out);
  }
  if (json) {
    std::cout << exporting::audit_json(audit, options, dataset).dump(2) << "\n";
    return 0;
  }
  std::printf(
      "%s: %zu datapoints in %zu shards, %zu damaged; %s: %zu collisions, %zu positives "
      "(> %g), %zu non-finite\n",
      dataset.string().c_str(), audit.count, audit.shards.size(), audit.damaged.size(),
      options.metric.c_str(), audit.collisions, audit.positives, options.bins.threshold,
      audit.nonfinite);
  for (const auto& d : audit.damaged)
    std::printf("  damaged: %s: %s\n", d.file.c_str(), d.reason.c_str());
  std::printf("  %-17s %8s %12s  %s\n", "method", "GVF", "relabelled", "edges");
  for (const auto& m : audit.methods) {
    std::string edges;
    for (double e : m.binning.edges) {
      char cell[24];
      std::snprintf(cell, sizeof cell, "%s%.4g", edges.empty() ? "" : ", ", e);
      edges += cell;
    }
    std::printf("  %-17s %8.4f %11.2f%%  %s\n", sessions::bin_method_name(m.binning.method),
                m.binning.gvf, 100 * m.stability.label_change, edges.c_str());
  }
  if (audit.shuffle.measured)
    std::printf("  shuffle: consecutive / random image difference %.3f%s\n", audit.shuffle.ratio,
                audit.shuffle.flagged ? " (consecutive images are alike: unshuffled?)" : "");
  if (!labels.empty())
    std::printf("  wrote %zu label shards (%s_NNNNN.npz)\n", labels.size(),
                exporting::label_field(options.bins.method).c_str());
  if (!out.empty()) std::printf("  report: %s/report.html\n", out.c_str());
  return 0;
}

// --shard I/N: pass 1 over the part's dataset shards into PART, for `audit merge`.
int run_part(const AuditCommandOptions& o, const CLI::App& command) {
  if (o.write_labels)
    throw Error("--write-labels: a part does not know the edges; give it to `audit merge`");
  if (o.out.empty()) throw Error("--shard: the part needs --out PART");
  sessions::TensorDatasetReader reader(o.dataset);
  const exporting::AuditPart part = exporting::read_dataset_part(reader, o.audit, *o.shard);
  Manifest manifest("audit", recorded_options(command), o.audit.seed);
  exporting::write_audit_part(part, o.out, manifest);
  manifest.write(o.out);
  const std::size_t m = part.dataset_shards;
  const nlohmann::json j = {{"dataset", o.dataset},
                            {"part", part.shard.text()},
                            {"first", part.shard.first(m)},
                            {"last", part.shard.last(m)},
                            {"shards", part.pass.shards.size()},
                            {"damaged", part.pass.damaged.size()},
                            {"datapoints", part.pass.metric.size()}};
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf(
      "%s: part %s, dataset shards [%zu, %zu) of %zu: %zu datapoints in %zu shards, %zu "
      "damaged\n  part: %s (join the parts with graspscope audit merge)\n",
      o.dataset.c_str(), part.shard.text().c_str(), part.shard.first(m), part.shard.last(m), m,
      part.pass.metric.size(), part.pass.shards.size(), part.pass.damaged.size(), o.out.c_str());
  return 0;
}

int run(AuditCommandOptions& o, const CLI::App& command) {
  o.audit.bins.method = sessions::parse_bin_method(o.method, "--method");
  o.audit.progress = !o.json && Progress::stderr_is_terminal();
  if (o.shard) return run_part(o, command);
  sessions::TensorDatasetReader reader(o.dataset);
  const sessions::AuditResult audit = sessions::audit_dataset(reader, o.audit);
  return report(audit, o.audit, o.dataset, o.write_labels, o.out,
                Manifest("audit", recorded_options(command), o.audit.seed), o.json);
}

// The parts joined and finished; the dataset is opened again only for what needs its files:
// the class samples' images and label shards.
int run_merge(const MergeCommandOptions& o, const CLI::App& command) {
  std::vector<exporting::AuditPart> parts;
  for (const std::string& folder : o.parts) parts.push_back(exporting::read_audit_part(folder));
  exporting::AuditPart merged = exporting::merge_audit_parts(std::move(parts));
  const sessions::AuditOptions& options = merged.options;
  const std::filesystem::path dataset = merged.pass.dataset;
  const auto& fields = merged.pass.fields;
  const bool images = options.samples_per_class > 0 &&
                      std::binary_search(fields.begin(), fields.end(), options.image_field);
  std::optional<sessions::TensorDatasetReader> reader;
  if (images || o.write_labels) {
    reader.emplace(dataset);
    exporting::require_same_dataset(merged, *reader);
  }
  const sessions::AuditResult audit =
      sessions::finish_audit(std::move(merged.pass), options, images ? &*reader : nullptr);
  return report(audit, options, dataset, o.write_labels, o.out,
                Manifest("audit merge", recorded_options(command), options.seed), o.json);
}

void add_merge_command(CLI::App& audit, Action& action) {
  auto options = std::make_shared<MergeCommandOptions>();
  CLI::App* cmd = audit.add_subcommand(
      "merge",
      "Join the parts of a sharded audit (audit DATASET --shard I/N --out PART, one per I) into "
      "what the single-process audit writes: the same audit.json (the metric column merged "
      "exactly: counts, edges, stability, shuffle check, class samples), figures and "
      "report.html. Refuses parts of different datasets or options, a part given twice, "
      "overlapping parts, a missing part and a folder that is not a complete part. Reads the "
      "dataset again only for the class samples' images and --write-labels.");
  cmd->add_option("parts", options->parts, "The part folders, in any order")->required();
  add_out_option(*cmd, options->out, "Write audit.json, figures and report.html here");
  cmd->add_flag("--write-labels", options->write_labels,
                "Write label shards of the parts' --method beside the dataset, as audit does");
  add_threads_option(*cmd);
  add_json_flag(*cmd, options->json, "Print audit.json");
  cmd->callback(
      [options, cmd, &action] { action = [options, cmd] { return run_merge(*options, *cmd); }; });
}

}  // namespace

void add_audit_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<AuditCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "audit",
      "Audit a Dex-Net tensor dataset (DIR/tensors/<field>_NNNNN.npz) before training: reads "
      "every shard once, reports fields, damaged shards (skipped and counted; --strict makes "
      "them errors), collisions, positives and non-finite metric values, bins the metric with "
      "every method side by side (edges, counts, GVF, edge stability), checks the shuffle, and "
      "with --out writes audit.json, figures and report.html. With --shard I/N it audits one "
      "part of the shards into --out PART; `audit merge` joins the parts.");
  cmd->add_option("dataset", options->dataset, "The dataset folder (required but with merge)");
  auto& a = options->audit;
  cmd->add_option("--metric", a.metric, "The metric field, matched exactly")->capture_default_str();
  cmd->add_option("--method", options->method,
                  "The binning method for --write-labels and the class samples")
      ->capture_default_str()
      ->check(CLI::IsMember({"percentile", "log", "jenks", "jenks-normalised", "threshold"}));
  cmd->add_option("--classes", a.bins.classes, "K classes, class 0 the collisions")
      ->capture_default_str()
      ->check(CLI::Range(2, 64));
  cmd->add_option("--threshold", a.bins.threshold, "Positives: metric > T")->capture_default_str();
  cmd->add_option("--bootstraps", a.bootstraps, "Resamples for edge stability")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  cmd->add_option("--samples", a.samples_per_class, "Random samples shown per class")
      ->capture_default_str()
      ->check(CLI::Range(0, 64));
  add_seed_option(*cmd, a.seed, "Seed of the resamples and samples");
  cmd->add_option("--fields", a.fields,
                  "Read and check only these fields (comma-separated); the metric and "
                  "collision_free are always read. Without the image field: no shuffle check, no "
                  "class samples. E.g. --fields robust_ferrari_canny skips the images")
      ->delimiter(',');
  add_threads_option(*cmd);
  cmd->add_flag("--strict", a.strict, "A damaged shard is an error (exit 2), not skipped");
  add_out_option(*cmd, options->out, "Write audit.json, figures and report.html here")
      ->required(false);
  cmd->add_flag("--write-labels", options->write_labels,
                "Write label shards of --method beside the dataset: "
                "tensors/binned_<method>_NNNNN.npz (int32 arr_0, -1 for non-finite)");
  add_shard_option(*cmd, options->shard,
                   "Audit only part I of N of the dataset's shards (in number order, contiguous, "
                   "balanced) into --out PART, for `audit merge`; not with --write-labels");
  add_json_flag(*cmd, options->json, "Print audit.json (with --shard: a summary of the part)");
  add_merge_command(*cmd, action);
  cmd->callback([options, cmd, &action] {
    if (cmd->get_subcommand("merge")->parsed()) return;
    if (options->dataset.empty()) throw CLI::RequiredError("dataset");
    action = [options, cmd] { return run(*options, *cmd); };
  });
}

}  // namespace graspscope::app
