// Human labels as CSV: the rows `labels export --format csv` writes (one a target and user, or a
// target's consensus), and the `id,label` files `labels import` reads, which may be either.
// RFC 4180 quoting; no cell holds a line break (labels' notes cannot).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/export/export.hpp"

namespace graspscope::exporting {

struct HumanLabelRow {
  std::string kind;  // "datapoint" or "grasp"
  std::string source, source_hash;
  std::int64_t part = 0, item = 0;    // shard and row, or CEM run and grasp id
  std::optional<std::int64_t> index;  // a datapoint's index in its dataset
  std::string user;                   // "majority" for a consensus
  std::string value, note;
  std::vector<std::string> tags;
  double time = 0;
};

// Header kind,source,source_hash,shard,row,index,run,grasp,user,value,note,tags,time (the unused
// pair of shard,row and run,grasp empty; tags joined by ';').
GRASPSCOPE_EXPORT_API void write_human_labels_csv(const std::vector<HumanLabelRow>& rows,
                                                  const std::filesystem::path& path);

struct ImportedLabel {
  std::int64_t index = 0;  // the datapoint's index in the dataset
  std::string value;
  std::string user, note;  // empty when the file has no such column
  std::size_t line = 0;
};

// A CSV whose header names an id column (`id` or `index`) and a label column (`label` or
// `value`), and optionally `user` and `note`. Error naming the file and line for a missing
// column, a row of another width or an id that is not a non-negative integer; the values are
// checked by the store.
GRASPSCOPE_EXPORT_API std::vector<ImportedLabel> read_imported_labels(
    const std::filesystem::path& path);

}  // namespace graspscope::exporting
