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

// The artifacts a manifest (or a replacing list) names inside its folder, added to paths once
// each; a file graspscope did not write lists nothing.
void add_listed_artifacts(const std::filesystem::path& file, std::vector<std::string>& paths) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return;
  try {
    const nlohmann::json listed = read_json_file(file);
    for (const auto& a : listed.at("artifacts")) {
      const std::string path = a.at("path").get<std::string>();
      if (inside_folder(path) && path != "manifest.json" &&
          std::find(paths.begin(), paths.end(), path) == paths.end())
        paths.push_back(path);
    }
  } catch (const std::exception&) {
    // Not a file graspscope wrote: it lists nothing to replace.
  }
}

}  // namespace

void Manifest::begin(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const fs::path manifest = dir / "manifest.json", replacing = dir / kReplacingFile;
  add_listed_artifacts(replacing, earlier_);
  add_listed_artifacts(manifest, earlier_);
  std::error_code ec;
  if (fs::is_regular_file(manifest, ec)) {
    nlohmann::json artifacts = nlohmann::json::array();
    for (const std::string& path : earlier_) artifacts.push_back({{"path", path}});
    write_json_file(replacing, {{"artifacts", artifacts}});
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
  std::error_code ec;
  std::filesystem::remove(dir / kReplacingFile, ec);
}

}  // namespace graspscope
