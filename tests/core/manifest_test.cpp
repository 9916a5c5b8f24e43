#include "graspscope/core/manifest.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/core/version.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

TEST(Manifest, RecordsArtifactsAndWhatMadeThem) {
  testing::ScratchDir dir;
  Manifest manifest("render", {{"--views", "3"}}, 11);
  manifest.add("depth.npy", "depth");
  manifest.add("views/00000/depth.npy", "depth");
  manifest.write(dir.path());
  const auto j = read_json_file(dir / "manifest.json");
  EXPECT_EQ(j["schema"], "graspscope.manifest/1");
  EXPECT_EQ(j["made_by"]["subcommand"], "render");
  EXPECT_EQ(j["made_by"]["version"], version());
  EXPECT_EQ(j["made_by"]["seed"], 11);
  EXPECT_EQ(j["made_by"]["options"]["--views"], "3");
  ASSERT_EQ(j["artifacts"].size(), 2u);
  EXPECT_EQ(j["artifacts"][1]["path"], "views/00000/depth.npy");
}

TEST(Manifest, NoSeedIsNull) {
  Manifest manifest("demo", nlohmann::json::object(), std::nullopt);
  EXPECT_TRUE(manifest.to_json()["made_by"]["seed"].is_null());
}

// A run into a folder that held an earlier run: the set of files is replaced as a whole.
TEST(Manifest, ARunReplacesTheEarlierRunsFilesAndKeepsOthers) {
  testing::ScratchDir dir;
  Manifest earlier("run", {}, 0);
  for (const char* name : {"results.json", "stale.png"}) {
    write_file_atomically(dir / name, "old");
    earlier.add(name, "x");
  }
  earlier.write(dir.path());
  write_file_atomically(dir / "notes.txt", "the user's");
  // A killed writer's temporary file (a process id that is gone), and a live one's.
  pid_t gone = 0;
  for (pid_t pid = 4194000; pid > 3000000 && gone == 0; --pid)
    if (::kill(pid, 0) != 0 && errno == ESRCH) gone = pid;
  ASSERT_NE(gone, 0);
  const std::string dead = ".results.tmp" + std::to_string(gone) + "_0.json";
  const std::string live = ".results.tmp" + std::to_string(::getpid()) + "_7.json";
  testing::write_text(dir / dead, "partial");
  testing::write_text(dir / live, "being written");

  Manifest run("run", {}, 0);
  run.begin(dir.path());
  EXPECT_FALSE(std::filesystem::exists(dir / "manifest.json")) << "no manifest until complete";
  EXPECT_FALSE(std::filesystem::exists(dir / dead));
  EXPECT_TRUE(std::filesystem::exists(dir / live));
  write_file_atomically(dir / "results.json", "new");
  run.add("results.json", "x");
  run.write(dir.path());
  EXPECT_EQ(testing::read_text(dir / "results.json"), "new");
  EXPECT_FALSE(std::filesystem::exists(dir / "stale.png"));
  EXPECT_EQ(testing::read_text(dir / "notes.txt"), "the user's");
  EXPECT_EQ(read_json_file(dir / "manifest.json")["artifacts"].size(), 1u);
}

// A run that begins and dies before its manifest leaves the folder without one, but hands the
// earlier run's list on: the next run to finish there still removes the earlier run's files.
TEST(Manifest, AKilledRunHandsTheEarlierRunsFilesOnToTheNext) {
  testing::ScratchDir dir;
  Manifest earlier("run", {}, 0);
  for (const char* name : {"results.json", "heatmap.png"}) {
    write_file_atomically(dir / name, "old");
    earlier.add(name, "x");
  }
  earlier.write(dir.path());
  write_file_atomically(dir / "notes.txt", "the user's");

  Manifest killed("run", {}, 0);
  killed.begin(dir.path());  // and never written
  EXPECT_FALSE(std::filesystem::exists(dir / "manifest.json"));
  ASSERT_TRUE(std::filesystem::exists(dir / Manifest::kReplacingFile));
  Manifest killed_again("run", {}, 0);
  killed_again.begin(dir.path());

  Manifest run("run", {}, 0);
  run.begin(dir.path());
  write_file_atomically(dir / "results.json", "new");
  run.add("results.json", "x");
  run.write(dir.path());
  EXPECT_FALSE(std::filesystem::exists(dir / "heatmap.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / Manifest::kReplacingFile));
  EXPECT_EQ(testing::read_text(dir / "results.json"), "new");
  EXPECT_EQ(testing::read_text(dir / "notes.txt"), "the user's");
}

}  // namespace
}  // namespace graspscope
