#include "graspscope/core/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <string>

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

// An output never replaces what is not a regular file: a FIFO, a device, a folder.
TEST(AtomicFile, NonRegularTargetsAreRefusedAndKept) {
  ScratchDir dir;
  ASSERT_EQ(::mkfifo((dir / "fifo.npy").c_str(), 0600), 0);
  std::filesystem::create_directories(dir / "folder.json");
  for (const char* name : {"fifo.npy", "folder.json"}) {
    try {
      write_file_atomically(dir / name, "x");
      FAIL() << name;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("would replace it"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(std::filesystem::is_fifo(dir / "fifo.npy"));
  EXPECT_TRUE(std::filesystem::is_directory(dir / "folder.json"));
  EXPECT_THROW(write_file_atomically("", "x"), Error);
  // Nothing else was left in the folder.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 2);
}

TEST(AtomicFile, AnOutputFolderThatCannotBeMadeIsARunError) {
  EXPECT_THROW(create_output_folder("/proc/graspscope_test/out"), RunError);
}

// Label shards into a dataset: all of them or none.
// A writer's temporary file stays while the writer runs and goes once it has exited, also while
// it is a zombie that nothing has reaped yet (as a killed item of a batch is, for a while).
TEST(AtomicFile, StaleTemporariesOfExitedWritersAreRemoved) {
  ScratchDir dir;
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  // Until waitpid below the child is a zombie.
  for (int i = 0; i < 200; ++i) {
    std::ifstream stat("/proc/" + std::to_string(child) + "/stat");
    std::string text;
    std::getline(stat, text);
    if (text.find(") Z ") != std::string::npos) break;
    ::usleep(10000);
  }
  const fs::path zombie = dir / (".cem.tmp" + std::to_string(child) + "_3.png");
  const fs::path running = dir / (".cem.tmp" + std::to_string(::getpid()) + "_4.png");
  const fs::path other = dir / "cem.png";
  for (const fs::path& p : {zombie, running, other}) testing::write_text(p, "x");
  remove_stale_temporaries(dir.path());
  EXPECT_FALSE(fs::exists(zombie));
  EXPECT_TRUE(fs::exists(running));
  EXPECT_TRUE(fs::exists(other));
  int status = 0;
  ::waitpid(child, &status, 0);
}

TEST(StagedFiles, AppearTogetherOrNotAtAll) {
  ScratchDir dir;
  write_file_atomically(dir / "a.npz", "old");
  {
    StagedFiles staged;
    write_file_atomically(staged.stage(dir / "a.npz"), "new a");
    write_file_atomically(staged.stage(dir / "sub" / "b.npz"), "new b");
    // The third one fails (a full disk): nothing is committed.
  }
  EXPECT_EQ(testing::read_text(dir / "a.npz"), "old");
  EXPECT_FALSE(std::filesystem::exists(dir / "sub" / "b.npz"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 2);  // a, sub
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir / "sub"), {}), 0);
  StagedFiles staged;
  write_file_atomically(staged.stage(dir / "a.npz"), "new a");
  write_file_atomically(staged.stage(dir / "sub" / "b.npz"), "new b");
  EXPECT_EQ(testing::read_text(dir / "a.npz"), "old");
  staged.commit();
  EXPECT_EQ(testing::read_text(dir / "a.npz"), "new a");
  EXPECT_EQ(testing::read_text(dir / "sub" / "b.npz"), "new b");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 2);
}

}  // namespace
}  // namespace graspscope
