#include "graspscope/serve/label_tables.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "api_error.hpp"
#include "dataset_view.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/npy.hpp"
#include "graspscope/core/numeric_file.hpp"
#include "graspscope/export/human_labels_file.hpp"
#include "graspscope/export/label_shards.hpp"
#include "graspscope/sessions/rater_agreement.hpp"
#include "run_catalogue.hpp"

namespace graspscope::serve {
namespace fs = std::filesystem;
namespace {

bool is_class(const std::string& value) {
  return label_number(value) >= 0 && value != "good" && value != "bad";
}

// The dataset's view, with its errors as bad input naming it.
template <typename F>
auto with_dataset(const fs::path& dataset, F&& use) {
  try {
    DatasetView view(dataset);
    return use(view);
  } catch (const ApiError& e) {
    throw_file_error(dataset, e.what());
  }
}

std::string canonical_text(const fs::path& folder) {
  std::error_code ec;
  const fs::path c = fs::canonical(folder, ec);
  if (ec) throw_file_error(folder, "is not a folder");
  return c.string();
}

}  // namespace

int label_number(const std::string& value) {
  if (value == "good") return 1;
  if (value == "bad") return 0;
  if (value == "unsure") return -2;
  return std::stoi(value);  // the store holds only checked values
}

std::vector<CurrentLabel> chosen_labels(const std::vector<CurrentLabel>& labels,
                                        const LabelChoice& choice,
                                        std::vector<std::string>& warnings) {
  std::set<std::string> users;
  for (const CurrentLabel& l : labels) users.insert(l.user);
  std::vector<CurrentLabel> out;
  if (choice.user) {
    for (const CurrentLabel& l : labels)
      if (l.user == *choice.user) out.push_back(l);
    return out;
  }
  if (!choice.majority) {
    if (users.size() > 1)
      throw Error("the store holds labels of " + std::to_string(users.size()) +
                  " users: choose one (--user) or their majority (--consensus majority)");
    return labels;
  }
  std::map<LabelTarget, std::map<std::string, int>> votes;
  std::map<LabelTarget, CurrentLabel> latest;
  for (const CurrentLabel& l : labels) {
    ++votes[l.target][l.value];
    latest[l.target] = l;
  }
  std::size_t ties = 0;
  for (const auto& [target, counts] : votes) {
    int best = 0, at_best = 0;
    std::string value;
    for (const auto& [v, n] : counts) {
      if (n > best) {
        best = n;
        at_best = 1;
        value = v;
      } else if (n == best) {
        ++at_best;
      }
    }
    if (at_best > 1) {
      ++ties;
      continue;
    }
    CurrentLabel l = latest.at(target);
    l.user = "majority";
    l.value = value;
    l.note.clear();
    l.tags.clear();
    out.push_back(std::move(l));
  }
  if (ties)
    warnings.push_back(std::to_string(ties) + " targets have no majority (a tie): left unlabelled");
  return out;
}

std::vector<fs::path> export_labels(const std::vector<CurrentLabel>& chosen,
                                    const LabelChoice& choice, const std::string& format,
                                    const fs::path& out, std::vector<std::string>& warnings) {
  std::vector<fs::path> written;
  if (format == "csv") {
    std::vector<exporting::HumanLabelRow> rows;
    std::map<std::string, std::unique_ptr<DatasetView>> views;
    for (const CurrentLabel& l : chosen) {
      exporting::HumanLabelRow r{l.target.kind, l.target.source, l.target.source_hash,
                                 l.target.part, l.target.item,   std::nullopt,
                                 l.user,        l.value,         l.note,
                                 l.tags,        l.time};
      if (l.target.kind == "datapoint" && fs::is_directory(l.target.source)) {
        auto& view = views[l.target.source];
        if (!view) view = std::make_unique<DatasetView>(l.target.source);
        if (const auto index = view->index_of(static_cast<int>(l.target.part),
                                              static_cast<std::size_t>(l.target.item)))
          r.index = static_cast<std::int64_t>(*index);
      }
      rows.push_back(std::move(r));
    }
    fs::create_directories(out);
    exporting::write_human_labels_csv(rows, out / "labels.csv");
    written.push_back(out / "labels.csv");
  } else if (format == "npy") {
    std::vector<std::int32_t> values;
    std::vector<std::int64_t> ids;
    for (const CurrentLabel& l : chosen) {
      values.push_back(label_number(l.value));
      ids.push_back(l.target.part);
      ids.push_back(l.target.item);
    }
    fs::create_directories(out);
    write_npy(out / "labels.npy", make_npy(NpyType::kInt32, {values.size()}, values.data()));
    write_npy(out / "ids.npy", make_npy(NpyType::kInt64, {values.size(), 2}, ids.data()));
    written.push_back(out / "labels.npy");
    written.push_back(out / "ids.npy");
    std::set<std::string> sources;
    for (const CurrentLabel& l : chosen) sources.insert(l.target.source);
    if (sources.size() > 1)
      warnings.push_back("labels of " + std::to_string(sources.size()) +
                         " sources in one array: --format csv names each row's source");
  } else if (format == "tensor") {
    std::map<std::string, std::vector<const CurrentLabel*>> by_dataset;
    std::size_t grasps = 0;
    for (const CurrentLabel& l : chosen) {
      if (l.target.kind == "datapoint")
        by_dataset[l.target.source].push_back(&l);
      else
        ++grasps;
    }
    if (grasps)
      warnings.push_back(std::to_string(grasps) +
                         " labels of grasps left out: label shards hold datapoints");
    // human_<the user>, or human_majority.
    std::string name = choice.majority ? "majority" : choice.user ? *choice.user : "";
    if (name.empty() && !chosen.empty()) name = chosen.front().user;
    const std::string field = "human_" + name;
    for (const auto& [source, labels] : by_dataset) {
      std::vector<exporting::LabelShard> shards = with_dataset(source, [](DatasetView& view) {
        std::vector<exporting::LabelShard> s;
        for (const auto& [number, rows] : view.shard_rows())
          s.push_back({number, std::vector<std::int32_t>(rows, -1)});
        return s;
      });
      std::map<std::int64_t, exporting::LabelShard*> by_number;
      for (exporting::LabelShard& shard : shards) by_number[shard.number] = &shard;
      std::size_t missing = 0;
      for (const CurrentLabel* l : labels) {
        const auto shard = by_number.find(l->target.part);
        if (shard == by_number.end() || l->target.item < 0 ||
            l->target.item >= static_cast<std::int64_t>(shard->second->labels.size())) {
          ++missing;
          continue;
        }
        shard->second->labels[l->target.item] = label_number(l->value);
      }
      if (missing)
        warnings.push_back(source + ": " + std::to_string(missing) +
                           " labels name rows the dataset no longer has");
      for (const fs::path& p : exporting::write_label_shards(source, field, shards))
        written.push_back(p);
    }
  } else {
    throw Error("--format: expected npy, csv or tensor, found '" + format + "'");
  }
  return written;
}

std::size_t import_labels(LabelStore& store, const fs::path& csv, const fs::path& dataset,
                          const std::string& user) {
  const std::vector<exporting::ImportedLabel> rows = exporting::read_imported_labels(csv);
  const std::string source = canonical_text(dataset);
  std::string identity;
  if (fs::exists(dataset / "config.json")) identity = stable_id(read_file(dataset / "config.json"));
  std::vector<LabelStore::Addition> additions;
  with_dataset(dataset, [&](DatasetView& view) {
    for (const exporting::ImportedLabel& r : rows) {
      const std::string who = r.user.empty() ? user : r.user;
      try {
        check_label(r.value, who, r.note, {});
      } catch (const Error& e) {
        throw_file_error(csv, "line " + std::to_string(r.line) + ": " + e.what());
      }
      if (static_cast<std::size_t>(r.index) >= view.rows())
        throw_file_error(csv, "line " + std::to_string(r.line) + ": id " + std::to_string(r.index) +
                                  " is past the dataset's " + std::to_string(view.rows()) +
                                  " datapoints");
      const auto [shard, row] = view.locate(static_cast<std::size_t>(r.index));
      additions.push_back({{"datapoint", source, identity, shard, static_cast<std::int64_t>(row)},
                           who,
                           r.value,
                           r.note,
                           {}});
    }
    return 0;
  });
  store.add_all(additions);
  return additions.size();
}

namespace {

// The class labels of one dataset as (index, class), in index order.
std::vector<std::pair<std::int64_t, int>> dataset_classes(const std::vector<CurrentLabel>& chosen,
                                                          DatasetView& view,
                                                          const std::string& source,
                                                          std::vector<std::string>& warnings) {
  std::vector<std::pair<std::int64_t, int>> out;
  std::size_t other = 0;
  for (const CurrentLabel& l : chosen) {
    if (l.target.kind != "datapoint" || l.target.source != source) continue;
    if (!is_class(l.value)) {
      ++other;
      continue;
    }
    if (const auto index =
            view.index_of(static_cast<int>(l.target.part), static_cast<std::size_t>(l.target.item)))
      out.emplace_back(static_cast<std::int64_t>(*index), label_number(l.value));
  }
  if (other)
    warnings.push_back(std::to_string(other) +
                       " good, bad or unsure labels left out: only classes compare");
  std::sort(out.begin(), out.end());
  if (out.empty())
    throw Error(source + ": no class labels of this dataset's datapoints in the store");
  return out;
}

}  // namespace

LabelAgreement agreement_with_bins(const std::vector<CurrentLabel>& chosen, const fs::path& dataset,
                                   const std::string& metric, const sessions::BinOptions& options) {
  const std::string source = canonical_text(dataset);
  return with_dataset(dataset, [&](DatasetView& view) {
    LabelAgreement a;
    const auto binned = view.binned(metric, options);
    a.predictions.classes = binned->binning.classes;
    for (const auto& [index, value] : dataset_classes(chosen, view, source, a.warnings)) {
      const int bin = binned->labels[index];
      if (value >= a.predictions.classes || bin < 0) continue;
      a.indices.push_back(index);
      a.predictions.truth.push_back(value);
      a.predictions.predicted.push_back(bin);
    }
    return a;
  });
}

LabelAgreement agreement_with_predictions(const std::vector<CurrentLabel>& chosen,
                                          const fs::path& dataset, const fs::path& predictions,
                                          int classes) {
  const std::string source = canonical_text(dataset);
  const NumericTable table = read_numeric_table(predictions);
  return with_dataset(dataset, [&](DatasetView& view) {
    LabelAgreement a;
    if (table.rows != view.rows())
      throw_file_error(predictions, "has " + std::to_string(table.rows) + " rows, the dataset " +
                                        std::to_string(view.rows()) + " datapoints");
    a.predictions.classes = table.columns > 1 ? static_cast<int>(table.columns) : classes;
    for (const auto& [index, value] : dataset_classes(chosen, view, source, a.warnings)) {
      int predicted = 0;
      if (table.columns > 1) {
        for (std::size_t c = 1; c < table.columns; ++c)
          if (table.at(index, c) > table.at(index, predicted)) predicted = static_cast<int>(c);
      } else {
        const double v = table.at(index, 0);
        if (!(v >= 0 && v < a.predictions.classes && v == std::floor(v)))
          throw_file_error(predictions, "row " + std::to_string(index) + ": " + std::to_string(v) +
                                            " is not a class id");
        predicted = static_cast<int>(v);
      }
      if (value >= a.predictions.classes) continue;
      a.indices.push_back(index);
      a.predictions.truth.push_back(value);
      a.predictions.predicted.push_back(predicted);
    }
    return a;
  });
}

UserAgreement agreement_between_users(const std::vector<CurrentLabel>& labels) {
  UserAgreement out;
  std::set<std::string> users, values;
  std::map<LabelTarget, std::map<std::string, std::string>> by_target;
  for (const CurrentLabel& l : labels) {
    users.insert(l.user);
    values.insert(l.value);
    by_target[l.target][l.user] = l.value;
  }
  out.users.assign(users.begin(), users.end());
  if (out.users.size() < 2)
    throw Error("agreement between users needs labels of two or more users");
  std::map<std::string, int> category;
  for (const std::string& v : values) category.emplace(v, static_cast<int>(category.size()));
  const int k = static_cast<int>(category.size());
  for (std::size_t i = 0; i < out.users.size(); ++i)
    for (std::size_t j = i + 1; j < out.users.size(); ++j) {
      std::vector<int> a, b;
      for (const auto& [target, given] : by_target)
        if (given.count(out.users[i]) && given.count(out.users[j])) {
          a.push_back(category.at(given.at(out.users[i])));
          b.push_back(category.at(given.at(out.users[j])));
        }
      out.pairs.push_back({out.users[i], out.users[j], a.size(), sessions::cohen_kappa(a, b, k)});
    }
  std::vector<std::vector<int>> counts;
  for (const auto& [target, given] : by_target) {
    if (given.size() != out.users.size()) continue;
    std::vector<int> row(k, 0);
    for (const auto& [user, value] : given) ++row[category.at(value)];
    counts.push_back(std::move(row));
  }
  out.items = counts.size();
  out.fleiss_kappa = sessions::fleiss_kappa(counts);
  return out;
}

}  // namespace graspscope::serve
