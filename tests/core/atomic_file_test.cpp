#include "graspscope/core/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <fstream>

#include "graspscope/core/error.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(
      std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(AtomicFile, WritesAndCreatesParents) {
  ScratchDir dir;
  write_file_atomically(dir / "a/b/c.txt", "hello");
  EXPECT_EQ(read_file(dir / "a/b/c.txt"), "hello");
  EXPECT_EQ(entries(dir / "a/b"), 1u);  // no temporary left behind
}

TEST(AtomicFile, FailedWriterLeavesNothing) {
  ScratchDir dir;
  write_file_atomically(dir / "keep.txt", "old");
  EXPECT_THROW(write_atomically(dir / "keep.txt",
                                [](const fs::path& tmp) {
                                  std::ofstream(tmp) << "half";
                                  throw Error("writer failed");
                                }),
               Error);
  EXPECT_EQ(read_file(dir / "keep.txt"), "old");
  EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(AtomicFile, ReadErrorsNameThePath) {
  ScratchDir dir;
  try {
    read_file(dir / "missing.txt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "missing.txt").string() + ": no such file");
  }
  try {
    read_file(dir.path());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos);
  }
}

TEST(AtomicFile, UnwritableFolderIsAnError) {
  ScratchDir dir;
  write_file_atomically(dir / "file", "x");
  EXPECT_THROW(write_file_atomically(dir / "file/inside.txt", "y"), Error);
}

// A full disk, as the file-size limit makes one: the run failed (exit 1), its input was good.
TEST(AtomicFile, WriteFailureIsARunError) {
  ScratchDir dir;
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  rlimit small = saved;
  small.rlim_cur = 1024;
  // Without a handler, going past the limit raises SIGXFSZ, which ends the process.
  const auto handler = std::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  try {
    write_file_atomically(dir / "big.bin", std::string(1 << 20, 'x'));
  } catch (const RunError& e) {
    threw = true;
    EXPECT_EQ(std::string(e.what()), (dir / "big.bin").string() + ": write failed (disk full?)");
  }
  setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, handler);
  EXPECT_TRUE(threw);
  EXPECT_EQ(entries(dir.path()), 0u);  // the temporary file is gone too
}

}  // namespace
}  // namespace graspscope
