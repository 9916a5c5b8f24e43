// Work on all cores: one thread pool for the process (TBB's), sized once by --threads, and the
// two shapes of parallel work the toolkit has. Both leave results independent of the number of
// threads when each index writes only its own slot: the caller's arrays are filled in index
// order whatever runs where.
#pragma once

#include <cstddef>
#include <functional>

#include "graspscope/core/export.hpp"

namespace graspscope {

// 0: every core (the default); 1 runs everything on the calling thread. Process-wide; a later
// call replaces the earlier.
GRASPSCOPE_CORE_API void set_thread_count(int threads);
GRASPSCOPE_CORE_API int thread_count();

// body(i) for every i in [0, n), on the pool.
GRASPSCOPE_CORE_API void parallel_for(std::size_t n, const std::function<void(std::size_t)>& body);

// produce(i) for i in [0, n) on the pool, at most in_flight at once, and consume(i) on one
// thread at a time in the order of i, each as soon as produce(i) is done: a pool of readers
// feeding checks in order. produce(i) may keep its result in slot i % in_flight: consume(i)
// runs before produce(i + in_flight) starts. An exception in either stops the rest and
// reaches the caller.
GRASPSCOPE_CORE_API void ordered_pipeline(std::size_t n, std::size_t in_flight,
                                          const std::function<void(std::size_t)>& produce,
                                          const std::function<void(std::size_t)>& consume);

}  // namespace graspscope
