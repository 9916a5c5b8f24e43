#include "graspscope/core/parallel.hpp"

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_pipeline.h>

#include <memory>
#include <mutex>

#include "graspscope/core/error.hpp"

namespace graspscope {
namespace {

std::mutex control_mutex;
std::unique_ptr<tbb::global_control> control;

}  // namespace

void set_thread_count(int threads) {
  GS_CHECK(threads >= 0, "a thread count is 0 (every core) or positive");
  const std::lock_guard<std::mutex> lock(control_mutex);
  control.reset();
  if (threads > 0)
    control = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    static_cast<std::size_t>(threads));
}

int thread_count() {
  return static_cast<int>(
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

void parallel_for(std::size_t n, const std::function<void(std::size_t)>& body) {
  if (n == 0) return;
  if (n == 1 || thread_count() == 1) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { body(i); });
}

void ordered_pipeline(std::size_t n, std::size_t in_flight,
                      const std::function<void(std::size_t)>& produce,
                      const std::function<void(std::size_t)>& consume) {
  GS_CHECK(in_flight >= 1, "a pipeline needs at least one item in flight");
  if (n == 0) return;
  if (thread_count() == 1) {
    for (std::size_t i = 0; i < n; ++i) {
      produce(i);
      consume(i);
    }
    return;
  }
  std::size_t next = 0;
  tbb::parallel_pipeline(
      in_flight, tbb::make_filter<void, std::size_t>(tbb::filter_mode::serial_in_order,
                                                     [&](tbb::flow_control& flow) -> std::size_t {
                                                       if (next == n) {
                                                         flow.stop();
                                                         return 0;
                                                       }
                                                       return next++;
                                                     }) &
                     tbb::make_filter<std::size_t, std::size_t>(tbb::filter_mode::parallel,
                                                                [&](std::size_t i) {
                                                                  produce(i);
                                                                  return i;
                                                                }) &
                     tbb::make_filter<std::size_t, void>(tbb::filter_mode::serial_in_order,
                                                         [&](std::size_t i) { consume(i); }));
}

}  // namespace graspscope
