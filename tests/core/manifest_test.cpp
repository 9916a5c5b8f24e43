#include "graspscope/core/manifest.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace graspscope
