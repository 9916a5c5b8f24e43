// Label shards beside a Dex-Net dataset's tensors, as autolab_core's TensorDataset reads them:
// tensors/<field>_%05d.npz (int32 arr_0, one value a datapoint, -1 for none), one for every shard,
// and the field added to config.json. All or nothing: every shard and config.json are staged
// beside their places and moved there together (StagedFiles).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "graspscope/export/export.hpp"

namespace graspscope::exporting {

struct LabelShard {
  int number = 0;                    // the shard's number, as its file names say
  std::vector<std::int32_t> labels;  // one a datapoint of the shard
};

// RunError naming the file that could not be written; the dataset is then as it was (a
// config.json that existed is kept, one that did not gets the fields gqcnn needs to read the
// new field). Returns the paths written, config.json last.
GRASPSCOPE_EXPORT_API std::vector<std::filesystem::path> write_label_shards(
    const std::filesystem::path& dataset, const std::string& field,
    const std::vector<LabelShard>& shards);

}  // namespace graspscope::exporting
