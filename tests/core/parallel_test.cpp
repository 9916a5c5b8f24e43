#include "graspscope/core/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace graspscope {
namespace {

TEST(Parallel, ForVisitsEveryIndexOnce) {
  for (int threads : {1, 2, 4}) {
    set_thread_count(threads);
    EXPECT_EQ(thread_count(), threads);
    std::vector<std::atomic<int>> seen(1000);
    parallel_for(seen.size(), [&](std::size_t i) { ++seen[i]; });
    for (const auto& s : seen) EXPECT_EQ(s.load(), 1);
  }
  set_thread_count(0);
  EXPECT_GE(thread_count(), 1);
}

TEST(Parallel, PipelineConsumesInOrderWithBoundedSlots) {
  for (int threads : {1, 3}) {
    set_thread_count(threads);
    constexpr std::size_t kInFlight = 4;
    std::vector<int> slots(kInFlight, -1);
    std::atomic<int> live{0}, most_live{0};
    std::vector<std::size_t> consumed;
    ordered_pipeline(
        200, kInFlight,
        [&](std::size_t i) {
          const int now = ++live;
          for (int seen = most_live; now > seen && !most_live.compare_exchange_weak(seen, now);) {
          }
          EXPECT_EQ(slots[i % kInFlight], -1) << "slot of " << i << " still full";
          slots[i % kInFlight] = static_cast<int>(i * i);
        },
        [&](std::size_t i) {
          EXPECT_EQ(slots[i % kInFlight], static_cast<int>(i * i));
          slots[i % kInFlight] = -1;
          consumed.push_back(i);
          --live;
        });
    ASSERT_EQ(consumed.size(), 200u);
    for (std::size_t i = 0; i < consumed.size(); ++i) EXPECT_EQ(consumed[i], i);
    EXPECT_LE(most_live.load(), static_cast<int>(kInFlight));
  }
  set_thread_count(0);
}

TEST(Parallel, AnExceptionReachesTheCaller) {
  set_thread_count(2);
  EXPECT_THROW(ordered_pipeline(
                   50, 2, [](std::size_t) {},
                   [](std::size_t i) {
                     if (i == 7) throw std::runtime_error("stop");
                   }),
               std::runtime_error);
  EXPECT_THROW(parallel_for(50,
                            [](std::size_t i) {
                              if (i == 30) throw std::runtime_error("stop");
                            }),
               std::runtime_error);
  set_thread_count(0);
}

}  // namespace
}  // namespace graspscope
