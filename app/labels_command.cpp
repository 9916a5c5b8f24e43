// graspscope labels export|agree|import: the human labels of a store (graspscope serve's), out
// into the files training code reads, measured against bins, a model or each other, and in
// from a CSV made elsewhere.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/manifest.hpp"
#include "graspscope/export/confusion_report.hpp"
#include "graspscope/serve/label_store.hpp"
#include "graspscope/serve/label_tables.hpp"
#include "graspscope/sessions/confusion_metrics.hpp"
#include "graspscope/sessions/tensor_dataset_reader.hpp"
#include "scene_options.hpp"
#include "shared_options.hpp"

namespace graspscope::app {
namespace {

struct LabelsOptions {
  std::string store, out, format = "csv", user, consensus, against, dataset, csv;
  std::string metric = "robust_ferrari_canny", method;
  int classes = 6;
  double threshold = 0.002;
  bool between_users = false, json = false;
};

serve::LabelChoice choice_of(const LabelsOptions& o) {
  serve::LabelChoice c;
  if (!o.user.empty()) c.user = o.user;
  if (!o.consensus.empty()) {
    if (o.consensus != "majority")
      throw Error("--consensus: expected majority, found '" + o.consensus + "'");
    if (c.user) throw Error("--user and --consensus: choose one");
    c.majority = true;
  }
  return c;
}

std::unique_ptr<serve::LabelStore> open_store(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw_file_error(path, "no such label store");
  return serve::LabelStore::open(path);
}

void print_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::cerr << "graspscope: warning: " << w << "\n";
}

int run_export(const LabelsOptions& o) {
  if (o.out.empty() && o.format != "tensor")
    throw Error("--out: the folder for --format " + o.format +
                " (only tensor writes beside the "
                "dataset)");
  const serve::LabelChoice choice = choice_of(o);
  auto store = open_store(o.store);
  std::vector<std::string> warnings;
  const auto chosen = serve::chosen_labels(store->current(), choice, warnings);
  const auto files = serve::export_labels(chosen, choice, o.format, o.out, warnings);
  print_warnings(warnings);
  if (o.json) {
    nlohmann::json j = {{"labels", chosen.size()}, {"files", nlohmann::json::array()}};
    for (const auto& f : files) j["files"].push_back(f.string());
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%zu labels exported into %zu files\n", chosen.size(), files.size());
    for (const auto& f : files) std::printf("  %s\n", f.c_str());
  }
  return 0;
}

std::string shown(const std::optional<double>& v) {
  if (!v) return "undefined";
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", *v);
  return text;
}

int run_agree(const LabelsOptions& o, const CLI::App& command) {
  auto store = open_store(o.store);
  std::vector<std::string> warnings;
  if (o.between_users) {
    if (!o.against.empty()) throw Error("--between-users and --against: choose one");
    const serve::UserAgreement a = serve::agreement_between_users(store->current());
    nlohmann::json pairs = nlohmann::json::array();
    for (const auto& p : a.pairs)
      pairs.push_back(
          {{"users", {p.a, p.b}},
           {"items", p.items},
           {"cohen_kappa", p.cohen_kappa ? nlohmann::json(*p.cohen_kappa) : nlohmann::json()}});
    if (o.json) {
      std::cout << nlohmann::json{{"users", a.users},
                                  {"items_all_labelled", a.items},
                                  {"pairs", pairs},
                                  {"fleiss_kappa", a.fleiss_kappa ? nlohmann::json(*a.fleiss_kappa)
                                                                  : nlohmann::json()}}
                       .dump(2)
                << "\n";
      return 0;
    }
    for (const auto& p : a.pairs)
      std::printf("%s and %s: %zu items both labelled, Cohen's kappa %s\n", p.a.c_str(),
                  p.b.c_str(), p.items, shown(p.cohen_kappa).c_str());
    std::printf("all %zu users: %zu items labelled by all, Fleiss' kappa %s\n", a.users.size(),
                a.items, shown(a.fleiss_kappa).c_str());
    return 0;
  }
  if (o.dataset.empty()) throw Error("--against needs --dataset, the dataset the labels are of");
  const auto chosen = serve::chosen_labels(store->current(), choice_of(o), warnings);
  serve::LabelAgreement agreement;
  std::string other;
  if (o.against.rfind("bins:", 0) == 0) {
    sessions::BinOptions bins;
    bins.method = sessions::parse_bin_method(o.against.substr(5), "--against bins:METHOD");
    bins.classes = o.classes;
    bins.threshold = o.threshold;
    bins.validate("--against");
    agreement = serve::agreement_with_bins(chosen, o.dataset, o.metric, bins);
    other = o.against.substr(5);
  } else if (o.against.rfind("predictions:", 0) == 0) {
    agreement =
        serve::agreement_with_predictions(chosen, o.dataset, o.against.substr(12), o.classes);
    other = std::filesystem::path(o.against.substr(12)).stem().string();
  } else {
    throw Error("--against: expected bins:METHOD or predictions:FILE, found '" + o.against + "'");
  }
  for (const std::string& w : agreement.warnings) warnings.push_back(w);
  print_warnings(warnings);
  exporting::EvaluatedModel model;
  model.name = other;
  model.predictions = agreement.predictions;
  model.metrics = sessions::confusion_metrics(model.predictions);
  print_warnings(model.metrics.warnings);
  if (!o.out.empty()) {
    exporting::ConfusionReportOptions report;
    report.ids.assign(agreement.indices.begin(), agreement.indices.end());
    // The cells show the datapoints' crops where the dataset has them.
    if (sessions::TensorDatasetReader(o.dataset).has_field(report.image_field))
      report.dataset = o.dataset;
    Manifest manifest("labels agree", recorded_options(command), std::nullopt);
    exporting::write_confusion_folder({model}, report, o.out, manifest);
    manifest.write(o.out);
  }
  if (o.json) {
    std::cout << exporting::confusion_report_json({model}).dump(2) << "\n";
    return 0;
  }
  const sessions::ConfusionMetrics& m = model.metrics;
  std::printf(
      "the people's labels (truth) against %s on %zu datapoints: accuracy %s, MAE %s bins, "
      "off-by-one %s, QWK %s, linear kappa %s\n",
      other.c_str(), m.samples, shown(m.accuracy).c_str(), shown(m.mae).c_str(),
      shown(m.off_by_one).c_str(), shown(m.qwk).c_str(), shown(m.kappa_linear).c_str());
  if (!o.out.empty()) std::printf("report: %s/report.html\n", o.out.c_str());
  return 0;
}

int run_import(const LabelsOptions& o) {
  auto store = serve::LabelStore::open(o.store);
  const std::size_t n =
      serve::import_labels(*store, o.csv, o.dataset, o.user.empty() ? "imported" : o.user);
  std::printf("%zu labels imported into %s\n", n, o.store.c_str());
  return 0;
}

// Which labels: --user U or --consensus majority (choice_of checks them).
void add_choice_options(CLI::App& command, LabelsOptions& options) {
  command.add_option("--user", options.user, "Only this user's labels");
  command.add_option("--consensus", options.consensus,
                     "majority: per target, the most given value");
}

}  // namespace

void add_labels_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<LabelsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "labels",
      "Human labels of grasps and datapoints in a label store (graspscope serve's SQLite file): "
      "export them (CSV, .npy, or label shards beside a dataset), measure their agreement with "
      "bins, a model or each other, or import a CSV of id,label.");
  cmd->require_subcommand(1);

  CLI::App* out = cmd->add_subcommand("export",
                                      "Export one label per target: a user's (--user) "
                                      "or the majority's (--consensus majority)");
  out->add_option("STORE", options->store, "The label store")->required();
  add_out_option(*out, options->out,
                 "Where csv and npy files go (tensor writes beside each dataset instead)")
      ->required(false);
  out->add_option("--format", options->format, "csv, npy or tensor")
      ->capture_default_str()
      ->check(CLI::IsMember({"csv", "npy", "tensor"}));
  add_choice_options(*out, *options);
  add_json_flag(*out, options->json);
  out->callback([&action, options] { action = [options] { return run_export(*options); }; });

  CLI::App* agree = cmd->add_subcommand(
      "agree", "Agreement of the labels with a binning, a model's predictions, or between users");
  agree->add_option("STORE", options->store, "The label store")->required();
  agree->add_option("--against", options->against,
                    "bins:METHOD (the dataset's metric binned as `bins` does) or "
                    "predictions:FILE (.npy, .npz, .csv or .txt: class ids or K probabilities a "
                    "datapoint)");
  agree->add_flag("--between-users", options->between_users,
                  "Cohen's kappa of each pair of users, Fleiss' kappa of all");
  agree->add_option("--dataset", options->dataset,
                    "The dataset the labels are of (with --against)");
  agree->add_option("--metric", options->metric, "The metric field bins:METHOD bins")
      ->capture_default_str();
  agree->add_option("--classes", options->classes, "K of the binning or of class-id predictions")
      ->capture_default_str()
      ->check(CLI::Range(2, 64));
  agree->add_option("--threshold", options->threshold, "The threshold method's T")
      ->capture_default_str();
  add_choice_options(*agree, *options);
  add_out_option(*agree, options->out,
                 "Write the confusion folder (metrics.json, figures, report.html) here")
      ->required(false);
  add_json_flag(*agree, options->json);
  agree->callback([&action, options, agree] {
    action = [options, agree] { return run_agree(*options, *agree); };
  });

  CLI::App* in = cmd->add_subcommand("import",
                                     "Import a CSV of id,label (optionally user, note) "
                                     "for a dataset's datapoints");
  in->add_option("CSV", options->csv,
                 "The labels: a header with id (or index) and label (or "
                 "value) columns")
      ->required();
  in->add_option("--store", options->store, "The label store (created if missing)")->required();
  in->add_option("--dataset", options->dataset, "The dataset whose datapoint indices the ids are")
      ->required();
  in->add_option("--user", options->user, "Who the labels are by, where a row names no user")
      ->default_str("imported");
  in->callback([&action, options] { action = [options] { return run_import(*options); }; });
}

}  // namespace graspscope::app
