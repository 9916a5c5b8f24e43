// The viewer's index: every graspscope output folder (a manifest.json: sessions, sample, score,
// render, audit and confusion outputs) and every Dex-Net tensor dataset (a tensors/ folder of
// .npz shards) under the roots, found by walking them without following symbolic links and
// without opening a shard. Summaries are read once per folder and kept until its main file
// changes, so a reload of the index costs a walk of the folders.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/core/stable_id.hpp"

namespace graspscope::serve {

struct Artifact {
  std::string path;  // relative to the folder; a folder ends with '/'
  std::string kind;  // what the manifest says it is
};

struct CatalogueEntry {
  std::string id;    // stable while the folder stays where it is: a hash of its path
  std::string kind;  // session, sample, score, render, audit, confusion, dataset, or a subcommand
  std::filesystem::path folder;  // canonical
  std::string name;              // the root's name, then the path below it
  std::int64_t modified = 0;     // seconds since the epoch of its main file
  nlohmann::json summary;        // what the index shows of it
  // What labels name it by besides its folder: a hash of a session's results.json or of a
  // dataset's config.json (empty without one).
  std::string identity;
  std::vector<Artifact> artifacts;  // the manifest's
  bool has_artifact(const std::string& path) const;
};

class RunCatalogue {
 public:
  // Error naming a root that is not a folder.
  explicit RunCatalogue(std::vector<std::filesystem::path> roots);

  // Walks the roots again: folders that appeared are added, removed ones dropped.
  std::vector<CatalogueEntry> scan();
  // From the last scan, rescanning once when the id is not known (at most once a second).
  std::optional<CatalogueEntry> find(const std::string& id);
  // The dataset entry whose folder is `folder`, when it is indexed.
  std::optional<CatalogueEntry> dataset_at(const std::filesystem::path& folder);
  // Whether path (canonical) lies inside one of the roots.
  bool inside_roots(const std::filesystem::path& path) const;

 private:
  std::optional<CatalogueEntry> entry_for(const std::filesystem::path& folder,
                                          const std::filesystem::path& root);

  std::vector<std::filesystem::path> roots_;  // canonical
  std::mutex mutex_;
  std::vector<CatalogueEntry> entries_;
  std::chrono::steady_clock::time_point last_scan_;
  struct Cached {
    std::filesystem::file_time_type modified;
    CatalogueEntry entry;
  };
  std::map<std::filesystem::path, Cached> cache_;
};

}  // namespace graspscope::serve
