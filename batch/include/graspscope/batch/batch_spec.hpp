// A batch file: a matrix of sessions (objects x stable poses x scorers x seeds through one
// session template) and lists of audits and confusions, expanded into items. An item's id is a
// hash of what it runs (its resolved session and the contents of the files it reads), so the
// same batch file names the same items on every run, machine and shard.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/batch/export.hpp"

namespace graspscope::batch {

// An audit part is `audit DATASET --shard I/N` of an audit given `parts: N`: the parts are
// joined by `audit merge` when the report is written.
enum class ItemKind { kSession, kAudit, kConfusion, kAuditPart };
// "session", "audit", "confusion", "audit part"
GRASPSCOPE_BATCH_API const char* item_kind_name(ItemKind kind);

struct BatchItem {
  std::string id;  // 16 hex digits
  ItemKind kind = ItemKind::kSession;
  // What the report's table shows: the object (a mesh's name or a scene file's stem; an audit's
  // dataset; a confusion's model), its stable pose, the scorer and the seed.
  std::string object;
  std::optional<int> pose;
  std::string scorer;
  std::optional<std::uint64_t> seed;
  // A session item: the resolved session file (every key, absolute paths) it runs.
  std::string session_yaml;
  // An audit or confusion item: the subcommand and its arguments, without --out.
  std::vector<std::string> arguments;
  // An audit part: the whole audit's id (the folder of its merge) and "I/N".
  std::string group, part;
};

// An audit in parts has at most this many.
inline constexpr std::size_t kMaxParts = 1000;

// "box, pose 0, analytic, seed 1": the item in words, for progress lines and messages.
GRASPSCOPE_BATCH_API std::string describe_item(const BatchItem& item);

struct BatchSpec {
  std::filesystem::path file;
  std::vector<BatchItem> items;  // sessions in matrix order, then audits, then confusions
};

// Reads, checks and expands a batch file. Every session key is checked as session files are;
// Error "FILE:LINE: key.path: what was found and what was expected" (with a did-you-mean), a
// mesh glob that matches nothing, or two entries that make the same item.
GRASPSCOPE_BATCH_API BatchSpec read_batch_file(const std::filesystem::path& path);

// A commented example of every key (`graspscope batch --defaults`).
// `assets`: the folder of the project's meshes the example names (so it runs as printed).
GRASPSCOPE_BATCH_API std::string batch_defaults_yaml(const std::filesystem::path& assets);

}  // namespace graspscope::batch
