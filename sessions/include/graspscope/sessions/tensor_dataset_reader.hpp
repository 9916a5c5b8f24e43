// Reading Dex-Net tensor datasets (DIR/tensors/<field>_NNNNN.npz, key arr_0) shard by shard, so
// that memory does not grow with the number of shards. Field names are matched exactly (a
// search for ferrari_canny does not pick up robust_ferrari_canny, as Dex-Net's substring readers
// do); shards are ordered by number. Damage is reported, never hidden: a shard file that is not
// a zip, is truncated, lacks arr_0, has another row count than the other fields of its shard,
// or is missing for one field but present for others makes its shard damaged, with the file and
// the reason. (Whether a shard's dtype or row shape disagrees with the field's other shards is
// for the caller to judge once it has seen them all: see dataset_audit.hpp.) A shard costs a few
// bytes a field while listed, so a dataset of 100 000 shards lists in megabytes. load() may run
// on several threads at once.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "graspscope/core/npy.hpp"
#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

struct DatasetShard {
  int number = 0;
  std::size_t index = 0;  // into shards()
};

class GRASPSCOPE_SESSIONS_API TensorDatasetReader {
 public:
  // Error naming dir when it has no tensors/ folder or no shard files.
  explicit TensorDatasetReader(std::filesystem::path dir);

  const std::filesystem::path& dir() const { return dir_; }
  const std::vector<std::string>& fields() const { return fields_; }   // sorted
  const std::vector<DatasetShard>& shards() const { return shards_; }  // by number
  bool has_field(const std::string& field) const;
  // The shard's file of the field (DIR/tensors/<field>_NNNNN.npz), whether or not it exists.
  std::filesystem::path file(const DatasetShard& shard, const std::string& field) const;
  // DIR/tensors/<field>_%05d.npz: the file's name unless the dataset wrote it with more digits.
  static std::filesystem::path usual_file(const std::filesystem::path& dir,
                                          const std::string& field, int number);

  // One shard's arrays for the given fields (all when empty); a damaged shard gives no arrays and
  // its damage: file and reason.
  struct Loaded {
    std::map<std::string, NpyArray> arrays;
    std::size_t rows = 0;
    std::optional<std::filesystem::path> damaged_file;
    std::string damage;
  };
  Loaded load(const DatasetShard& shard, const std::vector<std::string>& fields = {}) const;

 private:
  std::size_t field_index(const std::string& field) const;  // fields_.size() when none
  bool present(const DatasetShard& shard, std::size_t field) const {
    return present_[shard.index * fields_.size() + field];
  }

  std::filesystem::path dir_;
  std::vector<std::string> fields_;
  std::vector<DatasetShard> shards_;
  std::vector<bool> present_;  // shard x field: its file exists
  // Files whose number is not written %05d (e.g. 000001), by (shard index, field index).
  std::map<std::pair<std::size_t, std::size_t>, std::filesystem::path> unusual_names_;
};

}  // namespace graspscope::sessions
