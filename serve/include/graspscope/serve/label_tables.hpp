// What `graspscope labels` does with a store: one label chosen per target (a user's, or the
// majority's), exported as CSV, .npy arrays or label shards beside each dataset; labels made
// elsewhere imported; and the agreement of the labels with a binning of the dataset's metric,
// with a model's predictions, or between the people who labelled.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/serve/export.hpp"
#include "graspscope/serve/label_store.hpp"
#include "graspscope/sessions/confusion_metrics.hpp"
#include "graspscope/sessions/quality_bins.hpp"

namespace graspscope::serve {

// A label as a number: class k is k, good 1, bad 0, unsure -2 (and -1 is no label).
GRASPSCOPE_SERVE_API int label_number(const std::string& value);

struct LabelChoice {
  std::optional<std::string> user;  // only this user's labels
  bool majority = false;            // per target, the value most users gave (a tie: no label)
};

// One label per target. Error when several users labelled and neither a user nor the majority
// is chosen. warnings counts the targets a majority could not decide.
GRASPSCOPE_SERVE_API std::vector<CurrentLabel> chosen_labels(
    const std::vector<CurrentLabel>& labels, const LabelChoice& choice,
    std::vector<std::string>& warnings);

// format: csv (DIR/labels.csv), npy (DIR/labels.npy int32 values and DIR/ids.npy int64 rows of
// [part, item], one pair a source, named by its folder), or tensor (human_<user or majority>
// label shards beside each dataset, config.json updated; grasps are left out with a warning).
// Returns the files written.
GRASPSCOPE_SERVE_API std::vector<std::filesystem::path> export_labels(
    const std::vector<CurrentLabel>& chosen, const LabelChoice& choice, const std::string& format,
    const std::filesystem::path& out, std::vector<std::string>& warnings);

// The labels of an `id,label` CSV (human_labels_file.hpp) on the datapoints of dataset, added
// to the store as user (or each row's user) in one transaction after every row is checked.
// Error naming the file and line of the first bad row; nothing is added then.
GRASPSCOPE_SERVE_API std::size_t import_labels(LabelStore& store, const std::filesystem::path& csv,
                                               const std::filesystem::path& dataset,
                                               const std::string& user);

// The class labels of one dataset's datapoints (good, bad and unsure left out) as the truth, and
// what they are compared with at the same datapoints.
struct LabelAgreement {
  sessions::ClassPredictions predictions;  // truth: the people's; predicted: the other's
  std::vector<std::int64_t> indices;       // the datapoints, in index order
  std::vector<std::string> warnings;
};
// Against a binning of the dataset's metric (options as `bins`).
GRASPSCOPE_SERVE_API LabelAgreement agreement_with_bins(const std::vector<CurrentLabel>& chosen,
                                                        const std::filesystem::path& dataset,
                                                        const std::string& metric,
                                                        const sessions::BinOptions& options);
// Against a model's predictions, one row a datapoint index (class ids, or K probabilities).
GRASPSCOPE_SERVE_API LabelAgreement agreement_with_predictions(
    const std::vector<CurrentLabel>& chosen, const std::filesystem::path& dataset,
    const std::filesystem::path& predictions, int classes);

// Between the users of the targets labelled by every one of them: Cohen's kappa for each pair
// and Fleiss' kappa over all (nothing where undefined).
struct UserAgreement {
  std::vector<std::string> users;
  std::size_t items = 0;  // targets every user labelled
  struct Pair {
    std::string a, b;
    std::size_t items = 0;
    std::optional<double> cohen_kappa;
  };
  std::vector<Pair> pairs;
  std::optional<double> fleiss_kappa;
};
GRASPSCOPE_SERVE_API UserAgreement agreement_between_users(const std::vector<CurrentLabel>& labels);

}  // namespace graspscope::serve
