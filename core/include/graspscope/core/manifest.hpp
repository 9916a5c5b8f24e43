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

  // The file in which a run that has begun keeps the artifacts of the runs it replaces, so that
  // a run killed part-way hands them on to the next run into the folder.
  static constexpr char kReplacingFile[] = ".graspscope-replacing.json";

  // Before the first file of a run is written into dir, which may hold an earlier run: removes
  // the earlier manifest.json (a folder with a manifest is a complete set of files, so a run
  // killed part-way leaves none) and the temporary files of writers that are no longer running,
  // and remembers the earlier artifacts, for write() to replace: those of the manifest and those
  // a killed run kept in kReplacingFile, written back there (atomically) before the manifest
  // goes.
  void begin(const std::filesystem::path& dir);
  // path is relative to the output folder.
  void add(const std::string& path, const std::string& kind);
  const std::vector<nlohmann::json>& artifacts() const { return artifacts_; }
  nlohmann::json to_json() const;
  // The commit point, after every artifact: removes the earlier runs' artifacts (begin) that this
  // one did not write, never a file that no manifest listed, writes DIR/manifest.json
  // atomically, and then removes kReplacingFile.
  void write(const std::filesystem::path& dir) const;

 private:
  std::string subcommand_;
  nlohmann::json options_;
  std::optional<std::uint64_t> seed_;
  std::vector<nlohmann::json> artifacts_;
  std::vector<std::string> earlier_;  // begin(): the artifacts of the folder's earlier runs
};

}  // namespace graspscope
