// A part of a sharded audit (`audit DATASET --shard I/N --out PART`): what pass 1 gave over the
// part's dataset shards, written so that `audit merge` joins the parts into the pass over every
// shard and finishes it into exactly the single process's audit. PART holds part.json (schema
// graspscope.audit-part/1), metric.npy, collided.npy and, last, manifest.json (docs/formats.md).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "graspscope/core/manifest.hpp"
#include "graspscope/core/shard.hpp"
#include "graspscope/export/export.hpp"
#include "graspscope/sessions/dataset_audit.hpp"

namespace graspscope::exporting {

struct AuditPart {
  sessions::AuditPass pass;
  sessions::AuditOptions options;  // progress aside
  Shard shard;                     // I/N; a merge of every part is 0/1
  std::size_t dataset_shards = 0;  // M, the dataset's shards; the part holds shard.first(M) ..
  std::vector<std::string> dataset_fields;  // every field of the dataset
  std::filesystem::path folder;             // read_audit_part: where it was read from
};

// The part of the reader's dataset that shard holds, pass 1 over it read.
GRASPSCOPE_EXPORT_API AuditPart read_dataset_part(const sessions::TensorDatasetReader& reader,
                                                  const sessions::AuditOptions& options,
                                                  const Shard& shard);

// part.json, metric.npy and collided.npy into out, added to the manifest.
GRASPSCOPE_EXPORT_API void write_audit_part(const AuditPart& part, const std::filesystem::path& out,
                                            Manifest& manifest);

// Error naming the file when folder is not a complete part: no manifest.json (a part still
// running or killed), no graspscope.audit-part/1 part.json, arrays that disagree with it.
GRASPSCOPE_EXPORT_API AuditPart read_audit_part(const std::filesystem::path& folder);

// The parts joined in shard order into one part 0/1, whatever order they come in. Error naming a
// part's part.json when two are of different datasets or options, are the same part, or hold
// overlapping shards; naming the dataset when a part is missing (shards that no part holds, or
// an index of a split into N that no part has).
GRASPSCOPE_EXPORT_API AuditPart merge_audit_parts(std::vector<AuditPart> parts);

// Error naming the dataset when it no longer has the shards and fields that the part saw (read
// again for the class samples' images).
GRASPSCOPE_EXPORT_API void require_same_dataset(const AuditPart& part,
                                                const sessions::TensorDatasetReader& reader);

}  // namespace graspscope::exporting
