#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace graspscope {
namespace {

using testing::quoted;

TEST(DemoCommand, RunsTheDemoSessionAndPrintsItsReport) {
  testing::ScratchDir dir;
  const auto result = testing::run_graspscope("demo --out " + quoted(dir / "demo"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out, (dir / "demo" / "report.html").string() + "\n");
  for (const char* file : {"results.json", "report.html", "grasps.png", "cem.png", "heatmap.png",
                           "sampling.png", "crops.png", "depth.npy", "mask.npy", "session.yaml",
                           "timings.json", "manifest.json", "grasp_function_raw.npy"})
    EXPECT_TRUE(std::filesystem::exists(dir / "demo" / file)) << file;
  const auto check = testing::run_python(R"(
import sys, json, numpy as np
d = sys.argv[1]
m = np.load(d + "/mask.npy")
assert sorted(set(np.unique(m)) - {0}) == [1, 2, 3, 4, 5, 6], np.unique(m)
r = json.load(open(d + "/results.json"))
assert [o["name"] for o in r["objects"]] == ["box", "cylinder", "mug", "l_shape", "sphere", "plate"]
assert [len(i["candidates"]) for i in r["iterations"]] == [200, 50, 50, 50], [len(i["candidates"]) for i in r["iterations"]]
assert r["session"]["scorer"]["analytic"]["samples"] == 25
# The candidates lie on the objects: the mask is non-zero under every centre.
for it in r["iterations"]:
    for c in it["candidates"]:
        x, y = c["grasp"]["center"]
        assert m[int(round(y)), int(round(x))] > 0, (it["index"], c["id"])
# Several objects get candidates: one grasp function over all of them.
last = r["iterations"][-1]["candidates"]
print(len({int(m[int(round(c["grasp"]["center"][1])), int(round(c["grasp"]["center"][0]))]) for c in r["iterations"][0]["candidates"]}) >= 4)
)",
                                         quoted(dir / "demo"));
  EXPECT_EQ(check.out, "True\n") << check.err;
}

}  // namespace
}  // namespace graspscope
