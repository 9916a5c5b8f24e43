// `cmake --install` gives a lab's own C++ code find_package(graspscope) and graspscope::sessions:
// a consumer project samples and scores through the library as `sample` and `score` do.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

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
#include "graspscope/sessions/sample_run.hpp"
#include "graspscope/sessions/score_run.hpp"
static_assert(__cplusplus >= 202002L, "graspscope's targets carry C++20");
namespace gs = graspscope::sessions;
// argv: a mesh and where to write grasps.json. Prints the box's volume, then the grasps sampled
// and their mean expected quality.
int main(int argc, char** argv) {
  if (argc != 3) return 2;
  const auto m = graspscope::render::mass_properties(graspscope::render::make_box({0.1, 0.2, 0.3}));
  std::printf("%.6f\n", m.volume);
  gs::SceneSpec scene;
  gs::ObjectSpec object;
  object.mesh = argv[1];
  scene.objects = {object};
  gs::SampleSpec sample;
  sample.num_grasps = 20;
  sample.seed = 3;
  const gs::SampleRun run = gs::run_sample(scene, sample);
  gs::write_grasps_file(run.grasp_file(), argv[2]);
  gs::ScoreSpec score;
  score.scene = argv[1];
  score.seed = 3;
  score.scorer.analytic.uncertainty.samples = 5;
  const gs::ScoreRun scored = gs::run_score(argv[2], score);
  double mean = 0;
  for (const gs::GraspScore& s : scored.scores) mean += s.quality.expected;
  std::printf("%zu %.12f\n", scored.scores.size(), mean / scored.scores.size());
  return m.closed ? 0 : 1;
}
)");
  const auto build = testing::run_command("cmake -S " + shell_quote((dir / "consumer").string()) +
                                          " -B " + shell_quote((dir / "cbuild").string()) +
                                          " -DCMAKE_PREFIX_PATH=" + shell_quote(prefix.string()) +
                                          " -DCMAKE_BUILD_TYPE=Release && cmake --build " +
                                          shell_quote((dir / "cbuild").string()));
  ASSERT_EQ(build.exit_code, 0) << build.out << build.err;
  const std::string mesh = (prefix / "share/graspscope/assets/meshes/cylinder.ply").string();
  const auto run =
      testing::run_command(shell_quote((dir / "cbuild/consumer").string()) + " " +
                           shell_quote(mesh) + " " + shell_quote((dir / "grasps.json").string()));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // The executable's sample and score, with the same options, give the same grasps and qualities.
  const auto exe = shell_quote((prefix / "bin/graspscope").string());
  const auto sampled =
      testing::run_command(exe + " sample " + shell_quote(mesh) + " --grasps 20 --seed 3 --out " +
                           shell_quote((dir / "s").string()));
  ASSERT_EQ(sampled.exit_code, 0) << sampled.err;
  const auto scored =
      testing::run_command(exe + " score " + shell_quote((dir / "s/grasps.json").string()) +
                           " --scene " + shell_quote(mesh) + " --samples 5 --seed 3 --json --out " +
                           shell_quote((dir / "q").string()));
  ASSERT_EQ(scored.exit_code, 0) << scored.err;
  const auto summary = nlohmann::json::parse(scored.out);
  char expected[64];
  std::snprintf(expected, sizeof expected, "%zu %.12f\n", summary["grasps"].get<std::size_t>(),
                summary["mean_expected_quality"].get<double>());
  EXPECT_EQ(run.out, std::string("0.006000\n") + expected);
  EXPECT_GT(summary["mean_expected_quality"].get<double>(), 0.0);  // not a vacuous agreement
  EXPECT_EQ(testing::read_text(dir / "grasps.json"), testing::read_text(dir / "s/grasps.json"));
  // The installed executable finds its installed assets.
  const auto demo =
      testing::run_command(shell_quote((prefix / "bin/graspscope").string()) +
                           " demo --json --out " + shell_quote((dir / "demo").string()));
  EXPECT_EQ(demo.exit_code, 0) << demo.err;
}

}  // namespace
}  // namespace graspscope
