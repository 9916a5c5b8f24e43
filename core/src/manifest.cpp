#include "graspscope/core/manifest.hpp"

#include <algorithm>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/core/version.hpp"

namespace graspscope {

Manifest::Manifest(std::string subcommand, nlohmann::json options,
                   std::optional<std::uint64_t> seed)
    : subcommand_(std::move(subcommand)), options_(std::move(options)), seed_(seed) {}

namespace {

// A plain relative path inside the folder (what a manifest lists), never "../x" or "/x".
bool inside_folder(const std::string& path) {
  const std::filesystem::path p(path);
  if (path.empty() || !p.is_relative()) return false;
  for (const auto& part : p)
    if (part == "..") return false;
  return true;
}

}  // namespace

void Manifest::begin(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path manifest = dir / "manifest.json";
  if (fs::is_regular_file(manifest, ec)) {
    try {
      const nlohmann::json old = read_json_file(manifest);
      for (const auto& a : old.at("artifacts")) {
        const std::string path = a.at("path").get<std::string>();
        if (inside_folder(path) && path != "manifest.json") earlier_.push_back(path);
      }
    } catch (const std::exception&) {
      // Not a manifest graspscope wrote: it lists nothing to replace.
    }
    fs::remove(manifest, ec);
  }
  remove_stale_temporaries(dir);
}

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
  for (const std::string& path : earlier_) {
    const bool kept = std::any_of(artifacts_.begin(), artifacts_.end(),
                                  [&](const nlohmann::json& a) { return a["path"] == path; });
    std::error_code ec;
    if (!kept && std::filesystem::is_regular_file(dir / path, ec))
      std::filesystem::remove(dir / path, ec);
  }
  write_json_file(dir / "manifest.json", to_json());
}

}  // namespace graspscope
