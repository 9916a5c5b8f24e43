// graspscope audit DATASET: check a Dex-Net tensor dataset before training on it: fields,
// damage, collisions and positives, every binning method side by side with edge stability, a
// shuffle check, figures and a report; optionally label shards beside the dataset.
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/manifest.hpp"
#include "graspscope/core/progress.hpp"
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
  bool write_labels = false;
  bool json = false;
};

int run(AuditCommandOptions& o, const CLI::App& command) {
  o.audit.bins.method = sessions::parse_bin_method(o.method, "--method");
  o.audit.progress = !o.json && Progress::stderr_is_terminal();
  sessions::TensorDatasetReader reader(o.dataset);
  const sessions::AuditResult audit = sessions::audit_dataset(reader, o.audit);
  for (const auto& m : audit.methods)
    for (const std::string& w : m.binning.warnings)
      std::cerr << "graspscope: warning: " << w << "\n";
  std::vector<std::filesystem::path> labels;
  if (o.write_labels) labels = exporting::write_label_shards(audit, o.audit, o.dataset);
  if (!o.out.empty()) {
    Manifest manifest("audit", recorded_options(command), o.audit.seed);
    exporting::write_audit_folder(audit, o.audit, o.dataset, labels, o.out, manifest);
    manifest.write(o.out);
  }
  const nlohmann::json j = exporting::audit_json(audit, o.audit, o.dataset);
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf(
      "%s: %zu datapoints in %zu shards, %zu damaged; %s: %zu collisions, %zu positives "
      "(> %g), %zu non-finite\n",
      o.dataset.c_str(), audit.count, audit.shards.size(), audit.damaged.size(),
      o.audit.metric.c_str(), audit.collisions, audit.positives, o.audit.bins.threshold,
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
                exporting::label_field(o.audit.bins.method).c_str());
  if (!o.out.empty()) std::printf("  report: %s/report.html\n", o.out.c_str());
  return 0;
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
      "with --out writes audit.json, figures and report.html.");
  cmd->add_option("dataset", options->dataset, "The dataset folder")->required();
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
  add_json_flag(*cmd, options->json, "Print audit.json");
  cmd->callback(
      [options, cmd, &action] { action = [options, cmd] { return run(*options, *cmd); }; });
}

}  // namespace graspscope::app
