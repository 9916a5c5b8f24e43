#include "graspscope/core/progress.hpp"

#include <gtest/gtest.h>

namespace graspscope {
namespace {

TEST(Progress, DrawsOnlyWhenEnabled) {
  ::testing::internal::CaptureStderr();
  {
    Progress quiet("render views", 3, false);
    quiet.advance();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  ::testing::internal::CaptureStderr();
  {
    Progress shown("render views", 2, true);
    shown.advance();
    shown.advance();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(),
            "\rrender views 0/2\rrender views 1/2\rrender views 2/2\n");
}

}  // namespace
}  // namespace graspscope
