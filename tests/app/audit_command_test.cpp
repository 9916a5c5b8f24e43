// graspscope audit end to end on a dataset that `sample --dataset` wrote: audit.json, the
// report and figures, label shards read back with numpy against the printed edges, and bad
// datasets.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "graspscope/render/mesh_io.hpp"
#include "graspscope/render/primitives.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

namespace fs = std::filesystem;
using testing::quoted;
using testing::run_graspscope;

TEST(AuditCommand, AuditsASampledDatasetAndWritesLabels) {
  testing::ScratchDir dir;
  render::write_mesh(render::make_box({0.03, 0.05, 0.04}), dir / "box.stl");
  const auto sampled = run_graspscope("sample " + quoted(dir / "box.stl") +
                                      " --grasps 60 --gripper-width 0.08 --out " +
                                      quoted(dir / "sampled") + " --dataset " + quoted(dir / "ds"));
  ASSERT_EQ(sampled.exit_code, 0) << sampled.err;
  const auto r =
      run_graspscope("audit " + quoted(dir / "ds") + " --method jenks --write-labels --out " +
                     quoted(dir / "audit") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["schema"], "graspscope.audit/1");
  EXPECT_EQ(j["count"], 60);
  EXPECT_EQ(j["damaged"].size(), 0u);
  EXPECT_EQ(j["collisions_from"], "collision_free == 0");
  for (const char* m : {"percentile", "log", "jenks", "jenks-normalised", "threshold"})
    EXPECT_TRUE(j["methods"].contains(m)) << m;
  for (const char* f : {"audit.json", "report.html", "manifest.json", "class_samples.png"})
    EXPECT_TRUE(fs::exists(dir / "audit" / f)) << f;
  testing::write_text(dir / "edges.json", j["methods"]["jenks"]["edges"].dump());
  const auto check = testing::run_python(R"(
import sys, json, numpy as np
d = sys.argv[1] + "/tensors/"
edges = np.array(json.load(open(sys.argv[2])))
m = np.load(d + "robust_ferrari_canny_00000.npz")["arr_0"].astype(np.float64)
c = np.load(d + "collision_free_00000.npz")["arr_0"]
labels = np.load(d + "binned_jenks_00000.npz")["arr_0"]
assert labels.dtype == np.int32 and labels.shape == m.shape
assert (labels == np.where(c == 0, 0, 1 + np.digitize(m, edges))).all()
print("ok")
)",
                                         quoted(dir / "ds") + " " + quoted(dir / "edges.json"));
  EXPECT_EQ(check.out, "ok\n") << check.err;
  const std::string report = testing::read_text(dir / "audit/report.html");
  EXPECT_NE(report.find("class_samples.png"), std::string::npos);
}

TEST(AuditCommand, BadDatasetsExitTwo) {
  testing::ScratchDir dir;
  const auto none = run_graspscope("audit " + quoted(dir / "nothing"));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("no tensors/ folder"), std::string::npos) << none.err;
  fs::create_directories(dir / "ds/tensors");
  testing::write_text(dir / "ds/tensors/robust_ferrari_canny_00000.npz", "junk");
  const auto strict = run_graspscope("audit " + quoted(dir / "ds") + " --strict");
  EXPECT_EQ(strict.exit_code, 2);
  EXPECT_NE(strict.err.find("robust_ferrari_canny_00000.npz"), std::string::npos) << strict.err;
  const auto lenient = run_graspscope("audit " + quoted(dir / "ds"));
  EXPECT_EQ(lenient.exit_code, 2);  // the only shard is damaged: nothing left to audit
  EXPECT_NE(lenient.err.find("no readable shard left (1 damaged)"), std::string::npos)
      << lenient.err;
}

}  // namespace
}  // namespace graspscope
