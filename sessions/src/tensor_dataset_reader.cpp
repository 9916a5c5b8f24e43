#include "graspscope/sessions/tensor_dataset_reader.hpp"

#include <algorithm>
#include <cstdio>
#include <regex>
#include <set>

#include "graspscope/core/error.hpp"
#include "graspscope/core/npz.hpp"

namespace graspscope::sessions {
namespace fs = std::filesystem;
namespace {

std::string file_name(const std::string& field, int number) {
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, "_%05d.npz", number);
  return field + suffix;
}

}  // namespace

TensorDatasetReader::TensorDatasetReader(fs::path dir) : dir_(std::move(dir)) {
  const fs::path tensors = dir_ / "tensors";
  std::error_code ec;
  if (!fs::is_directory(tensors, ec))
    throw_file_error(dir_, "not a Dex-Net tensor dataset (no tensors/ folder)");
  static const std::regex shard_file(R"(^(.+)_(\d{5,})\.npz$)");
  struct Found {
    int number;
    std::string field, name;
  };
  std::vector<Found> found;
  std::set<std::string> fields;
  for (const auto& entry : fs::directory_iterator(tensors, ec)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (!std::regex_match(name, m, shard_file)) continue;
    if (m[2].length() > 9)
      throw_file_error(entry.path(),
                       "shard number " + m[2].str() +
                           " is beyond the range of shard numbers (at most 9 digits)");
    found.push_back({std::stoi(m[2].str()), m[1].str(), name});
    fields.insert(m[1].str());
  }
  if (ec) throw_file_error(tensors, "cannot be listed: " + ec.message());
  if (found.empty()) throw_file_error(tensors, "holds no shard files (<field>_NNNNN.npz)");
  fields_.assign(fields.begin(), fields.end());
  std::vector<int> numbers;
  for (const Found& f : found) numbers.push_back(f.number);
  std::sort(numbers.begin(), numbers.end());
  numbers.erase(std::unique(numbers.begin(), numbers.end()), numbers.end());
  for (std::size_t i = 0; i < numbers.size(); ++i) shards_.push_back({numbers[i], i});
  present_.assign(shards_.size() * fields_.size(), false);
  for (const Found& f : found) {
    const std::size_t shard =
        std::lower_bound(numbers.begin(), numbers.end(), f.number) - numbers.begin();
    const std::size_t field = field_index(f.field);
    present_[shard * fields_.size() + field] = true;
    if (f.name != file_name(f.field, f.number)) unusual_names_[{shard, field}] = tensors / f.name;
  }
}

bool TensorDatasetReader::has_field(const std::string& field) const {
  return std::binary_search(fields_.begin(), fields_.end(), field);
}

std::size_t TensorDatasetReader::field_index(const std::string& field) const {
  const auto it = std::lower_bound(fields_.begin(), fields_.end(), field);
  return it != fields_.end() && *it == field ? static_cast<std::size_t>(it - fields_.begin())
                                             : fields_.size();
}

fs::path TensorDatasetReader::file(const DatasetShard& shard, const std::string& field) const {
  const auto unusual = unusual_names_.find({shard.index, field_index(field)});
  if (unusual != unusual_names_.end()) return unusual->second;
  return usual_file(dir_, field, shard.number);
}

fs::path TensorDatasetReader::usual_file(const fs::path& dir, const std::string& field,
                                         int number) {
  return dir / "tensors" / file_name(field, number);
}

TensorDatasetReader::Loaded TensorDatasetReader::load(
    const DatasetShard& shard, const std::vector<std::string>& wanted) const {
  Loaded out;
  auto damage = [&](const fs::path& file, const std::string& reason) {
    out.arrays.clear();
    out.rows = 0;
    out.damaged_file = file;
    out.damage = reason;
    return out;
  };
  // Every field must have this shard, whatever is loaded.
  for (std::size_t f = 0; f < fields_.size(); ++f) {
    if (!present(shard, f))
      return damage(file(shard, fields_[f]),
                    "missing, while other fields have shard " + std::to_string(shard.number));
  }
  const std::vector<std::string>& fields = wanted.empty() ? fields_ : wanted;
  std::optional<std::string> first_field;
  for (const std::string& field : fields) {
    GS_CHECK(has_field(field), "load() asked for a field the dataset does not have");
    const fs::path path = file(shard, field);
    NpzEntries entries;
    try {
      entries = read_npz(path);
    } catch (const Error& e) {
      std::string reason = e.what();
      const std::string prefix = path.string() + ": ";
      if (reason.rfind(prefix, 0) == 0) reason = reason.substr(prefix.size());
      return damage(path, reason);
    }
    auto it = std::find_if(entries.begin(), entries.end(),
                           [](const auto& e) { return e.first == "arr_0"; });
    if (it == entries.end()) return damage(path, "has no arr_0 array");
    NpyArray& array = it->second;
    if (array.shape.empty()) return damage(path, "arr_0 is a scalar, not one row per datapoint");
    if (first_field && array.shape[0] != out.rows)
      return damage(path, std::to_string(array.shape[0]) + " rows, " + *first_field + " has " +
                              std::to_string(out.rows) + " in this shard");
    if (!first_field) {
      first_field = field;
      out.rows = array.shape[0];
    }
    out.arrays[field] = std::move(array);
  }
  return out;
}

}  // namespace graspscope::sessions
