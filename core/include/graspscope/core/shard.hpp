// One of N balanced parts of a job (`--shard I/N`, a Slurm array task's index): part I holds
// the contiguous items [first, last) of the job's M items in its fixed order, so the same index
// always gives the same items, every item is in exactly one part, and parts differ by at most one.
#pragma once

#include <cstddef>
#include <string>

#include "graspscope/core/export.hpp"

namespace graspscope {

struct GRASPSCOPE_CORE_API Shard {
  std::size_t index = 0;  // I, in [0, count)
  std::size_t count = 1;  // N >= 1

  std::size_t first(std::size_t items) const;
  std::size_t last(std::size_t items) const;  // one past the part's last item
  bool holds(std::size_t item, std::size_t items) const;
  // "I/N"
  std::string text() const;
};

// Parses "I/N" (0 <= I < N <= kMaxShards); Error naming `what` (e.g. "--shard") otherwise.
inline constexpr std::size_t kMaxShards = 1000000;
GRASPSCOPE_CORE_API Shard parse_shard(const std::string& text, const std::string& what);

}  // namespace graspscope
