#include "graspscope/export/label_shards.hpp"

#include <cstdio>

#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/core/npz.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;

std::vector<fs::path> write_label_shards(const fs::path& dataset, const std::string& field,
                                         const std::vector<LabelShard>& shards) {
  std::vector<std::pair<fs::path, fs::path>> written;  // temporary -> final
  const auto remove_written = [&] {
    std::error_code ec;
    for (const auto& [temporary, final_path] : written) fs::remove(temporary, ec);
  };
  std::size_t datapoints = 0;
  try {
    for (const LabelShard& shard : shards) {
      char name[200];
      std::snprintf(name, sizeof name, "%s_%05d.npz", field.c_str(), shard.number);
      const fs::path path = dataset / "tensors" / name;
      const fs::path temporary = dataset / "tensors" / (std::string(".") + name + ".partial.npz");
      written.emplace_back(temporary, path);
      write_npz(temporary,
                {{"arr_0", make_npy(NpyType::kInt32, {shard.labels.size()}, shard.labels.data())}});
      datapoints += shard.labels.size();
    }
    nlohmann::json config;
    if (fs::exists(dataset / "config.json")) config = read_json_file(dataset / "config.json");
    if (!config.is_object()) config = nlohmann::json::object();
    if (!config.contains("datapoints_per_file") && !shards.empty())
      config["datapoints_per_file"] = shards.front().labels.size();
    if (!config.contains("num_datapoints")) config["num_datapoints"] = datapoints;
    config["fields"][field] = {{"dtype", "int32"}};
    const fs::path temporary = dataset / ".config.json.partial";
    written.emplace_back(temporary, dataset / "config.json");
    write_json_file(temporary, config);
  } catch (...) {
    remove_written();
    throw;
  }
  std::vector<fs::path> out;
  for (const auto& [temporary, final_path] : written) {
    std::error_code ec;
    fs::rename(temporary, final_path, ec);
    if (ec) {
      remove_written();
      throw RunError(final_path.string() + ": cannot be written: " + ec.message());
    }
    out.push_back(final_path);
  }
  return out;
}

}  // namespace graspscope::exporting
