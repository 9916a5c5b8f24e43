// manifest.json of an output folder: each artifact's path and kind, and what made them
// (subcommand, options, version, seed).
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/core/export.hpp"

namespace graspscope {

class GRASPSCOPE_CORE_API Manifest {
 public:
  Manifest(std::string subcommand, nlohmann::json options, std::optional<std::uint64_t> seed);

  // path is relative to the output folder.
  void add(const std::string& path, const std::string& kind);
  const std::vector<nlohmann::json>& artifacts() const { return artifacts_; }
  nlohmann::json to_json() const;
  // Writes DIR/manifest.json atomically.
  void write(const std::filesystem::path& dir) const;

 private:
  std::string subcommand_;
  nlohmann::json options_;
  std::optional<std::uint64_t> seed_;
  std::vector<nlohmann::json> artifacts_;
};

}  // namespace graspscope
