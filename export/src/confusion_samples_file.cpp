#include "graspscope/export/confusion_samples_file.hpp"

#include <algorithm>

#include "graspscope/core/error.hpp"
#include "graspscope/core/npz.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;
namespace {

const NpyArray& member(const NpzEntries& entries, const std::string& name, NpyType type,
                       std::size_t dims, const fs::path& path) {
  const auto found =
      std::find_if(entries.begin(), entries.end(), [&](const auto& e) { return e.first == name; });
  if (found == entries.end()) throw_file_error(path, "has no member " + name);
  const NpyArray& a = found->second;
  if (a.type != type || a.shape.size() != dims)
    throw_file_error(path, name + ": expected " + std::string(npy_descr(type)) + " with " +
                               std::to_string(dims) + " dimensions");
  return a;
}

bool has_member(const NpzEntries& entries, const std::string& name) {
  return std::any_of(entries.begin(), entries.end(),
                     [&](const auto& e) { return e.first == name; });
}

}  // namespace

ConfusionSamples confusion_samples(const std::vector<sessions::ClassPredictions>& models,
                                   const std::vector<double>& ids,
                                   const std::optional<fs::path>& dataset) {
  GS_CHECK(!models.empty(), "at least one model");
  ConfusionSamples s;
  s.classes = models.front().classes;
  s.truth = models.front().truth;
  const bool all_probabilities = std::all_of(
      models.begin(), models.end(), [](const auto& m) { return m.probabilities.has_value(); });
  if (all_probabilities) s.probabilities.emplace();
  for (const sessions::ClassPredictions& m : models) {
    GS_CHECK(m.truth == s.truth, "the models predict the same samples");
    s.predicted.push_back(m.predicted);
    if (all_probabilities) s.probabilities->push_back(*m.probabilities);
  }
  if (dataset) {
    GS_CHECK(ids.size() == s.truth.size(), "one id per sample");
    for (const double id : ids) s.ids.push_back(static_cast<std::int64_t>(id));
    s.dataset = fs::absolute(*dataset).lexically_normal();
  }
  return s;
}

void write_confusion_samples(const ConfusionSamples& s, const fs::path& path) {
  const std::size_t n = s.truth.size(), models = s.predicted.size();
  const auto k = static_cast<std::size_t>(s.classes);
  std::vector<std::int32_t> truth(s.truth.begin(), s.truth.end()), predicted;
  for (const auto& model : s.predicted)
    predicted.insert(predicted.end(), model.begin(), model.end());
  const std::int32_t classes = s.classes;
  NpzEntries entries = {{"classes", make_npy(NpyType::kInt32, {1}, &classes)},
                        {"truth", make_npy(NpyType::kInt32, {n}, truth.data())},
                        {"predicted", make_npy(NpyType::kInt32, {models, n}, predicted.data())}};
  if (s.probabilities) {
    std::vector<double> p;
    for (const auto& model : *s.probabilities)
      for (const auto& row : model) p.insert(p.end(), row.begin(), row.end());
    entries.emplace_back("probabilities", make_npy(NpyType::kFloat64, {models, n, k}, p.data()));
  }
  if (s.dataset) {
    entries.emplace_back("ids", make_npy(NpyType::kInt64, {n}, s.ids.data()));
    const std::string text = s.dataset->string();
    entries.emplace_back("dataset", make_npy(NpyType::kUint8, {text.size()}, text.data()));
  }
  write_npz(path, entries);
}

ConfusionSamples read_confusion_samples(const fs::path& path) {
  const NpzEntries entries = read_npz(path);
  ConfusionSamples s;
  const NpyArray& k = member(entries, "classes", NpyType::kInt32, 1, path);
  const int classes = k.shape[0] == 1 ? k.values<std::int32_t>()[0] : 0;  // [K]
  if (classes < 2 || classes > 64) throw_file_error(path, "classes: expected one K in 2 .. 64");
  const NpyArray& truth = member(entries, "truth", NpyType::kInt32, 1, path);
  const NpyArray& predicted = member(entries, "predicted", NpyType::kInt32, 2, path);
  const std::size_t n = truth.shape[0], models = predicted.shape[0];
  if (predicted.shape[1] != n || models == 0)
    throw_file_error(path, "predicted: expected one row of " + std::to_string(n) + " per model");
  const auto t = truth.values<std::int32_t>();
  s.truth.assign(t.begin(), t.end());
  const auto p = predicted.values<std::int32_t>();
  for (std::size_t m = 0; m < models; ++m)
    s.predicted.emplace_back(p.begin() + m * n, p.begin() + (m + 1) * n);
  if (has_member(entries, "probabilities")) {
    const NpyArray& a = member(entries, "probabilities", NpyType::kFloat64, 3, path);
    if (a.shape[0] != models || a.shape[1] != n)
      throw_file_error(path, "probabilities: expected models x samples x classes");
    const auto width = static_cast<std::size_t>(classes);
    if (a.shape[2] != width)
      throw_file_error(path, "probabilities: expected " + std::to_string(classes) + " columns");
    const auto v = a.values<double>();
    s.probabilities.emplace(models);
    for (std::size_t m = 0; m < models; ++m)
      for (std::size_t i = 0; i < n; ++i) {
        const auto row = v.begin() + (m * n + i) * width;
        (*s.probabilities)[m].emplace_back(row, row + width);
      }
  }
  s.classes = classes;
  if (std::any_of(s.truth.begin(), s.truth.end(), [&](int c) { return c < 0 || c >= classes; }) ||
      std::any_of(p.begin(), p.end(), [&](int c) { return c < 0 || c >= classes; }))
    throw_file_error(path, "a class id outside 0 .. " + std::to_string(classes - 1));
  if (has_member(entries, "ids")) {
    const NpyArray& ids = member(entries, "ids", NpyType::kInt64, 1, path);
    if (ids.shape[0] != n) throw_file_error(path, "ids: expected one per sample");
    const auto v = ids.values<std::int64_t>();
    s.ids.assign(v.begin(), v.end());
    const NpyArray& dataset = member(entries, "dataset", NpyType::kUint8, 1, path);
    const auto bytes = dataset.values<char>();
    s.dataset = fs::path(std::string(bytes.begin(), bytes.end()));
  }
  return s;
}

}  // namespace graspscope::exporting
