#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace graspscope {
namespace {

TEST(DemoCommand, RendersTheDemoSceneAndListsItsFiles) {
  testing::ScratchDir dir;
  const auto result =
      testing::run_graspscope("demo --out " + testing::shell_quote((dir / "demo").string()));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("rendered 6 objects"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find((dir / "demo" / "depth.png").string()), std::string::npos)
      << result.out;
  const auto check = testing::run_python(R"(
import sys, json, numpy as np
m = np.load(sys.argv[1] + "/mask.npy")
assert sorted(set(np.unique(m)) - {0}) == [1, 2, 3, 4, 5, 6], np.unique(m)
scene = json.load(open(sys.argv[1] + "/scene.json"))
assert [o["name"] for o in scene["objects"]] == ["box", "cylinder", "mug", "l_shape", "sphere", "plate"]
assert all(o["closed"] for o in scene["objects"])
print("ok")
)",
                                         testing::shell_quote((dir / "demo").string()));
  EXPECT_EQ(check.out, "ok\n") << check.err;
}

}  // namespace
}  // namespace graspscope
