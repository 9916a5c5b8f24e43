// `cmake --install` gives a lab's own C++ code find_package(graspscope) and graspscope::sessions.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace graspscope {
namespace {

using testing::shell_quote;

TEST(Install, ConsumerProjectBuildsAndRuns) {
  testing::ScratchDir dir;
  const auto prefix = dir / "prefix";
  const auto install = testing::run_command("cmake --install " + shell_quote(GRASPSCOPE_BUILD_DIR) +
                                            " --prefix " + shell_quote(prefix.string()));
  ASSERT_EQ(install.exit_code, 0) << install.err;
  EXPECT_TRUE(std::filesystem::exists(prefix / "bin" / "graspscope"));
  EXPECT_TRUE(std::filesystem::exists(prefix / "include/graspscope/sessions/scene_spec.hpp"));
  // A header that only its own room uses (ROOM/src/) is not part of the package.
  EXPECT_FALSE(std::filesystem::exists(prefix / "include/graspscope/sessions/jenks.hpp"));
  // The generated export header that every public header of the room includes.
  EXPECT_TRUE(std::filesystem::exists(prefix / "include/graspscope/sessions/export.hpp"));
  EXPECT_TRUE(std::filesystem::exists(prefix / "share/graspscope/assets/sessions/demo.yaml"));

  std::filesystem::create_directories(dir / "consumer");
  testing::write_text(dir / "consumer/CMakeLists.txt", R"(cmake_minimum_required(VERSION 3.25)
project(consumer CXX)
find_package(graspscope 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE graspscope::sessions)
)");
  // The consumer asks for no standard: linking graspscope::sessions must bring C++20 (the public
  // headers use std::span), as target_compile_features(PUBLIC) does.
  testing::write_text(dir / "consumer/main.cpp", R"(#include <cstdio>
#include "graspscope/render/mass_properties.hpp"
#include "graspscope/render/primitives.hpp"
#include "graspscope/sessions/quality_bins.hpp"
static_assert(__cplusplus >= 202002L, "graspscope's targets carry C++20");
int main() {
  const auto m = graspscope::render::mass_properties(graspscope::render::make_box({0.1, 0.2, 0.3}));
  std::printf("%.6f\n", m.volume);
  return m.closed ? 0 : 1;
}
)");
  const auto build = testing::run_command("cmake -S " + shell_quote((dir / "consumer").string()) +
                                          " -B " + shell_quote((dir / "cbuild").string()) +
                                          " -DCMAKE_PREFIX_PATH=" + shell_quote(prefix.string()) +
                                          " -DCMAKE_BUILD_TYPE=Release && cmake --build " +
                                          shell_quote((dir / "cbuild").string()));
  ASSERT_EQ(build.exit_code, 0) << build.out << build.err;
  const auto run = testing::run_command(shell_quote((dir / "cbuild/consumer").string()));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, "0.006000\n");
  // The installed executable finds its installed assets.
  const auto demo =
      testing::run_command(shell_quote((prefix / "bin/graspscope").string()) +
                           " demo --json --out " + shell_quote((dir / "demo").string()));
  EXPECT_EQ(demo.exit_code, 0) << demo.err;
}

}  // namespace
}  // namespace graspscope
