#include "graspscope/core/manifest.hpp"

#include "graspscope/core/json_file.hpp"
#include "graspscope/core/version.hpp"

namespace graspscope {

Manifest::Manifest(std::string subcommand, nlohmann::json options,
                   std::optional<std::uint64_t> seed)
    : subcommand_(std::move(subcommand)), options_(std::move(options)), seed_(seed) {}

void Manifest::add(const std::string& path, const std::string& kind) {
  artifacts_.push_back({{"path", path}, {"kind", kind}});
}

nlohmann::json Manifest::to_json() const {
  nlohmann::json made_by = {{"tool", "graspscope"},
                            {"version", version()},
                            {"subcommand", subcommand_},
                            {"options", options_}};
  made_by["seed"] = seed_ ? nlohmann::json(*seed_) : nlohmann::json(nullptr);
  return {{"schema", "graspscope.manifest/1"}, {"made_by", made_by}, {"artifacts", artifacts_}};
}

void Manifest::write(const std::filesystem::path& dir) const {
  write_json_file(dir / "manifest.json", to_json());
}

}  // namespace graspscope
