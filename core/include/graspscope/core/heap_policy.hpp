// Work that allocates and frees buffers of megabytes over and over (llvmpipe's per-frame
// buffers, dataset shards) is several times slower with glibc's default thresholds: each large
// block goes back to the kernel when freed and is faulted in again page by page. This keeps
// blocks up to 64 MiB in the heap. Process-wide and idempotent.
#pragma once

#include "graspscope/core/export.hpp"

namespace graspscope {

GRASPSCOPE_CORE_API void keep_large_buffers_in_heap();

}  // namespace graspscope
