#include "graspscope/core/progress.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace graspscope {
namespace {

TEST(Progress, DrawsOnlyWhenEnabledTheFirstAndTheLastStepAlways) {
  ::testing::internal::CaptureStderr();
  {
    Progress quiet("render views", 3, false);
    quiet.advance();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  ::testing::internal::CaptureStderr();
  {
    Progress shown("render views", 1000, true);
    for (int i = 0; i < 1000; ++i) shown.advance();
  }
  const std::string drawn = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(drawn.rfind("\rrender views 0/1000\x1b[K", 0), 0u) << drawn;
  const std::string last = "\rrender views 1000/1000\x1b[K\n";
  ASSERT_GE(drawn.size(), last.size());
  EXPECT_EQ(drawn.substr(drawn.size() - last.size()), last);
  // Redrawn at most every 0.1 s: a thousand quick steps draw a few lines, not a thousand.
  EXPECT_LT(std::count(drawn.begin(), drawn.end(), '\r'), 20);
}

TEST(Progress, TimeLeftAtTheRateSoFar) {
  EXPECT_EQ(Progress::timing_text(0.5, 1, 10), "");  // too early to tell
  EXPECT_EQ(Progress::timing_text(10, 0, 10), "");
  EXPECT_EQ(Progress::timing_text(10, 10, 10), "");
  EXPECT_EQ(Progress::timing_text(10, 5, 10), ", 10 s so far, about 10 s left");
  EXPECT_EQ(Progress::timing_text(30, 1, 100), ", 30 s so far, about 50 min left");
  EXPECT_EQ(Progress::timing_text(120, 1, 100), ", 2 min so far, about 3.3 h left");
}

}  // namespace
}  // namespace graspscope
