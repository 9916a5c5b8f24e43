#include "graspscope/core/error.hpp"

#include <gtest/gtest.h>

#include <string>
#include <type_traits>

namespace graspscope {
namespace {

TEST(RunError, MessageIsOneLine) {
  const RunError e(
      "renderer: cannot load the back end\n  a.so: no such file\n\n  b.so: bad ELF  \n");
  EXPECT_STREQ(e.what(), "renderer: cannot load the back end; a.so: no such file; b.so: bad ELF");
  EXPECT_STREQ(RunError("sample: no antipodal grasps").what(), "sample: no antipodal grasps");
}

TEST(RunError, IsNotABadInputError) {
  static_assert(!std::is_base_of_v<Error, RunError>);
  static_assert(!std::is_base_of_v<RunError, Error>);
  // The CLI tells exit 1 from exit 2 by catching Error first: a RunError must pass it by.
  try {
    try {
      throw RunError("x");
    } catch (const Error&) {
      FAIL() << "a RunError was caught as bad input";
    }
  } catch (const RunError& e) {
    EXPECT_STREQ(e.what(), "x");
  }
}

TEST(RunError, FileFormNamesThePath) {
  try {
    throw_file_run_error("/tmp/out/depth.npy", "write failed (disk full?)");
  } catch (const RunError& e) {
    EXPECT_STREQ(e.what(), "/tmp/out/depth.npy: write failed (disk full?)");
    return;
  }
  FAIL() << "no RunError";
}

TEST(InvariantError, NamesFileAndLine) {
  try {
    GS_CHECK(1 + 1 == 3, "arithmetic");
  } catch (const InvariantError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("error_test.cpp:"), std::string::npos) << what;
    EXPECT_NE(what.find("internal check failed (1 + 1 == 3): arithmetic"), std::string::npos)
        << what;
    return;
  }
  FAIL() << "no InvariantError";
}

TEST(Error, IsOnePrintableLine) {
  // A file's key with an ANSI escape and a message of several lines.
  const Error e("f.yaml:3: unknown key '\x1b[2Jx'\n  expected one of\n\n  a, b\t c\x7f");
  EXPECT_EQ(std::string(e.what()),
            "f.yaml:3: unknown key '\\x1b[2Jx'; expected one of; a, b  c\\x7f");
  EXPECT_EQ(printable_line("plain"), "plain");
}

}  // namespace
}  // namespace graspscope
