// A batch's output folder: batch.json (the items, in order: the plan every shard and the report
// read), specs/ID.yaml (each session item's resolved session), items/ID/ (each item's own output
// folder), failures/ID.json (why an item failed, until it succeeds), logs/ID.log (its stderr)
// and merged/GROUP/ (an audit in parts, joined).
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/batch/batch_spec.hpp"
#include "graspscope/batch/export.hpp"

namespace graspscope::batch {

inline constexpr const char* kPlanSchema = "graspscope.batch-plan/1";

struct BatchFolder {
  std::filesystem::path dir;
  std::filesystem::path plan() const { return dir / "batch.json"; }
  std::filesystem::path spec(const std::string& id) const { return dir / "specs" / (id + ".yaml"); }
  std::filesystem::path item(const std::string& id) const { return dir / "items" / id; }
  std::filesystem::path failure(const std::string& id) const {
    return dir / "failures" / (id + ".json");
  }
  std::filesystem::path log(const std::string& id) const { return dir / "logs" / (id + ".log"); }
  // The whole audit of an audit in parts, joined by `audit merge`.
  std::filesystem::path merged(const std::string& group) const { return dir / "merged" / group; }
};

// Writes batch.json and the specs (atomically; unchanged files are left alone, so shards that
// write the same plan at once do not disturb each other).
GRASPSCOPE_BATCH_API void write_plan(const BatchSpec& spec, const BatchFolder& folder);
// The items batch.json lists (without their session text); Error naming the file when it is
// missing or not a batch plan.
GRASPSCOPE_BATCH_API std::vector<BatchItem> read_plan(const BatchFolder& folder);
// The batch file batch.json was written from.
GRASPSCOPE_BATCH_API std::filesystem::path planned_batch_file(const BatchFolder& folder);

// The command line of an item after the executable: `run SPEC --out DIR` or the audit's or
// confusion's arguments with --out DIR.
GRASPSCOPE_BATCH_API std::vector<std::string> item_command(const BatchItem& item,
                                                           const BatchFolder& folder);

// Whether dir holds a complete output of subcommand: its manifest.json (made_by as check
// accepts, when given) and every artifact that lists.
GRASPSCOPE_BATCH_API bool output_complete(
    const std::filesystem::path& dir, const std::string& subcommand,
    const std::function<bool(const nlohmann::json& made_by)>& check = {});
// Whether the item's folder holds a complete run of it: output_complete of the item's
// subcommand (a run's names the item's spec file).
GRASPSCOPE_BATCH_API bool item_complete(const BatchItem& item, const BatchFolder& folder);

// What failures/ID.json records.
struct ItemFailure {
  int exit_code = 1;    // 2 bad input, 1 a failed stage, 128 + N killed by signal N
  std::string message;  // the last line the item printed on stderr
  double seconds = 0;
};
GRASPSCOPE_BATCH_API void write_failure(const BatchFolder& folder, const std::string& id,
                                        const ItemFailure& failure);
GRASPSCOPE_BATCH_API std::optional<ItemFailure> read_failure(const BatchFolder& folder,
                                                             const std::string& id);

}  // namespace graspscope::batch
