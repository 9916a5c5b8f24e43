#include "graspscope/export/label_shards.hpp"

#include <cstdio>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/core/npz.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;

std::vector<fs::path> write_label_shards(const fs::path& dataset, const std::string& field,
                                         const std::vector<LabelShard>& shards) {
  StagedFiles staged;  // all shards and config.json, or (an exception part-way) none
  std::vector<fs::path> written;
  std::size_t datapoints = 0;
  for (const LabelShard& shard : shards) {
    char name[200];
    std::snprintf(name, sizeof name, "%s_%05d.npz", field.c_str(), shard.number);
    const fs::path path = dataset / "tensors" / name;
    write_npz(staged.stage(path),
              {{"arr_0", make_npy(NpyType::kInt32, {shard.labels.size()}, shard.labels.data())}});
    written.push_back(path);
    datapoints += shard.labels.size();
  }
  nlohmann::json config;
  if (fs::exists(dataset / "config.json")) config = read_json_file(dataset / "config.json");
  if (!config.is_object()) config = nlohmann::json::object();
  if (!config.contains("datapoints_per_file") && !shards.empty())
    config["datapoints_per_file"] = shards.front().labels.size();
  if (!config.contains("num_datapoints")) config["num_datapoints"] = datapoints;
  config["fields"][field] = {{"dtype", "int32"}};
  write_json_file(staged.stage(dataset / "config.json"), config);
  written.push_back(dataset / "config.json");
  staged.commit();
  return written;
}

}  // namespace graspscope::exporting
