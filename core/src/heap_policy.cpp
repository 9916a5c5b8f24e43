#include "graspscope/core/heap_policy.hpp"

#include <malloc.h>

namespace graspscope {

void keep_large_buffers_in_heap() {
  static const bool done = [] {
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    return true;
  }();
  (void)done;
}

}  // namespace graspscope
