// graspscope bins VALUES --method M: a grasp metric binned into quality classes, with the
// edges, counts, class means, sums of squares and goodness of variance fit; per-value labels
// with --labels-out.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/npy.hpp"
#include "graspscope/core/numeric_file.hpp"
#include "graspscope/export/binning_json.hpp"
#include "graspscope/sessions/quality_bins.hpp"
#include "shared_options.hpp"

namespace graspscope::app {
namespace {

struct BinsOptions {
  std::string values, key, collision_free, collision_key, labels_out;
  std::string method = "jenks-normalised";
  sessions::BinOptions bins;
  bool stability = false;
  int bootstraps = 10;
  std::uint64_t seed = 0;
  bool json = false;
};

// Which metric values a class holds, for the table.
std::string class_range(const sessions::Binning& b, int c) {
  auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return std::string(text);
  };
  if (b.method == sessions::BinMethod::kThreshold)
    return (c == 0 ? "<= " : "> ") + number(b.edges[0]) + (c == 0 ? " or collision" : "");
  if (c == 0) return "collision";
  const std::size_t e = static_cast<std::size_t>(c - 1);
  if (e > b.edges.size()) return "(empty)";
  const std::string from = e == 0 ? "" : ">= " + number(b.edges[e - 1]);
  const std::string to = e < b.edges.size() ? "< " + number(b.edges[e]) : "";
  return from.empty() ? (to.empty() ? "all" : to) : to.empty() ? from : from + ", " + to;
}

int run(BinsOptions& o) {
  o.bins.method = sessions::parse_bin_method(o.method, "--method");
  o.bins.validate("bins");
  const std::vector<double> values = read_numeric_values(o.values, o.key);
  std::vector<std::uint8_t> collided;
  if (!o.collision_free.empty()) {
    const std::vector<double> free = read_numeric_values(o.collision_free, o.collision_key);
    if (free.size() != values.size())
      throw_file_error(o.collision_free, "has " + std::to_string(free.size()) + " values, " +
                                             o.values + " has " + std::to_string(values.size()));
    for (double f : free) collided.push_back(f == 0.0);  // Dex-Net's collision_free: 0 collides
  }
  const sessions::MetricColumn column{values, collided};
  const sessions::Binning binning = sessions::bin_metric(column, o.bins, o.values);
  for (const std::string& w : binning.warnings) std::cerr << "graspscope: warning: " << w << "\n";
  nlohmann::json report = exporting::binning_json(binning);
  report["values"] = values.size();
  if (o.stability) {
    RandomStream random(o.seed);
    report["stability"] = exporting::edge_stability_json(
        sessions::edge_stability(column, o.bins, binning, random, o.bootstraps));
  }
  if (!o.labels_out.empty()) {
    const std::vector<std::int32_t> labels = sessions::label_values(binning, column);
    write_npy(o.labels_out, make_npy(NpyType::kInt32, {labels.size()}, labels.data()));
  }
  if (o.json) {
    std::cout << report.dump(2) << "\n";
    return 0;
  }
  std::printf("%s: %zu values, %s into %d classes (class 0: collisions), GVF %.4f\n",
              o.values.c_str(), values.size(), sessions::bin_method_name(binning.method),
              binning.classes, binning.gvf);
  if (binning.nonfinite > 0) std::printf("  %zu non-finite values (label -1)\n", binning.nonfinite);
  std::printf(
      "  class  value  range                              count         mean          wss\n");
  for (int c = 0; c < binning.classes; ++c) {
    std::printf("  %5d  %5.2f  %-30s %9zu %12.6g %12.6g\n", c, binning.class_values[c],
                class_range(binning, c).c_str(), binning.counts[c], binning.means[c],
                binning.within_ss[c]);
  }
  if (o.stability)
    std::printf(
        "  edge stability: %.2f%% of values within %.0f%% of the range of an edge; "
        "%.2f%% of labels change on bootstrap resamples (at most %.2f%%)\n",
        100 * report["stability"]["share_near_edges"].get<double>(),
        100 * report["stability"]["tolerance"].get<double>(),
        100 * report["stability"]["label_change"].get<double>(),
        100 * report["stability"]["label_change_max"].get<double>());
  return 0;
}

}  // namespace

void add_bins_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<BinsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bins",
      "Bin a grasp metric (e.g. robust epsilon) into quality classes: class 0 the collisions "
      "(metric 0, or --collision-free), classes 1..K-1 the rest by percentile, log scale, exact "
      "Jenks natural breaks, normalised Jenks (z-scored, clipped at 3 sigma) or a threshold. "
      "Prints the edges (metric units), counts, class means, within-class sums of squares and "
      "the goodness of variance fit.");
  cmd->add_option("values", options->values, "The metric: .npy, .npz, .csv or .txt")->required();
  cmd->add_option("--key", options->key,
                  "The .npz member or .csv column (name or 0-based index) holding the metric");
  cmd->add_option("--method", options->method, "Binning method")
      ->capture_default_str()
      ->check(CLI::IsMember({"percentile", "log", "jenks", "jenks-normalised", "threshold"}));
  cmd->add_option("--classes", options->bins.classes, "K classes, class 0 included")
      ->capture_default_str()
      ->check(CLI::Range(2, 64));
  cmd->add_option("--threshold", options->bins.threshold,
                  "threshold: class 1 is metric > T (strict, as gqcnn trains)")
      ->capture_default_str();
  cmd->add_option("--clip", options->bins.clip_sigma,
                  "jenks-normalised: clip z-scores at +-this many standard deviations")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--collision-free", options->collision_free,
                  "Collision flags, one per value (Dex-Net's collision_free: 0 = in collision)");
  cmd->add_option("--collision-key", options->collision_key,
                  "The .npz member or .csv column of --collision-free");
  cmd->add_option("--labels-out", options->labels_out,
                  "Write one int32 label per value to this .npy (-1 for non-finite values)");
  cmd->add_flag("--stability", options->stability,
                "Also measure edge stability: values near an edge, labels changing on bootstrap "
                "resamples");
  cmd->add_option("--bootstraps", options->bootstraps, "Resamples for --stability")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  add_seed_option(*cmd, options->seed, "Seed of the resamples");
  add_json_flag(*cmd, options->json,
                "Print {method, classes, edges, counts, means, wss, gvf, classes_possible, "
                "warnings, ...} as JSON");
  cmd->callback([options, &action] { action = [options] { return run(*options); }; });
}

}  // namespace graspscope::app
