#include "graspscope/sessions/tensor_dataset_reader.hpp"

#include <algorithm>
#include <regex>
#include <set>

#include "graspscope/core/error.hpp"
#include "graspscope/core/npz.hpp"

namespace graspscope::sessions {
namespace fs = std::filesystem;

TensorDatasetReader::TensorDatasetReader(fs::path dir) : dir_(std::move(dir)) {
  const fs::path tensors = dir_ / "tensors";
  std::error_code ec;
  if (!fs::is_directory(tensors, ec))
    throw_file_error(dir_, "not a Dex-Net tensor dataset (no tensors/ folder)");
  static const std::regex shard_file(R"(^(.+)_(\d{5,})\.npz$)");
  std::map<int, DatasetShard> by_number;
  std::set<std::string> fields;
  for (const auto& entry : fs::directory_iterator(tensors, ec)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (!std::regex_match(name, m, shard_file)) continue;
    if (m[2].length() > 9)
      throw_file_error(entry.path(),
                       "shard number " + m[2].str() +
                           " is beyond the range of shard numbers (at most 9 digits)");
    const int number = std::stoi(m[2].str());
    by_number[number].number = number;
    by_number[number].files[m[1].str()] = entry.path();
    fields.insert(m[1].str());
  }
  if (ec) throw_file_error(tensors, "cannot be listed: " + ec.message());
  if (by_number.empty()) throw_file_error(tensors, "holds no shard files (<field>_NNNNN.npz)");
  fields_.assign(fields.begin(), fields.end());
  for (auto& [number, shard] : by_number) shards_.push_back(std::move(shard));
}

bool TensorDatasetReader::has_field(const std::string& field) const {
  return std::binary_search(fields_.begin(), fields_.end(), field);
}

TensorDatasetReader::Loaded TensorDatasetReader::load(const DatasetShard& shard,
                                                      const std::vector<std::string>& wanted) {
  Loaded out;
  auto damage = [&](const fs::path& file, const std::string& reason) {
    out.arrays.clear();
    out.rows = 0;
    out.damaged_file = file;
    out.damage = reason;
    return out;
  };
  // Every field must have this shard, whatever is loaded.
  for (const std::string& field : fields_) {
    if (shard.files.count(field) == 0) {
      char name[64];
      std::snprintf(name, sizeof name, "_%05d.npz", shard.number);
      return damage(dir_ / "tensors" / (field + name),
                    "missing, while other fields have shard " + std::to_string(shard.number));
    }
  }
  const std::vector<std::string>& fields = wanted.empty() ? fields_ : wanted;
  std::optional<std::string> first_field;
  for (const std::string& field : fields) {
    const fs::path& file = shard.files.at(field);
    NpzEntries entries;
    try {
      entries = read_npz(file);
    } catch (const Error& e) {
      std::string reason = e.what();
      const std::string prefix = file.string() + ": ";
      if (reason.rfind(prefix, 0) == 0) reason = reason.substr(prefix.size());
      return damage(file, reason);
    }
    auto it = std::find_if(entries.begin(), entries.end(),
                           [](const auto& e) { return e.first == "arr_0"; });
    if (it == entries.end()) return damage(file, "has no arr_0 array");
    NpyArray& array = it->second;
    if (array.shape.empty()) return damage(file, "arr_0 is a scalar, not one row per datapoint");
    if (first_field && array.shape[0] != out.rows)
      return damage(file, std::to_string(array.shape[0]) + " rows, " + *first_field + " has " +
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
