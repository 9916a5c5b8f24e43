// graspscope score end to end: the analytic scorer's distributions recomputed in numpy from its
// per-perturbation samples, its metrics equal to those `sample --dataset` stores, predictions
// files through numpy's soft-max, and an ONNX network.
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

// A box sampled with a wide gripper, so that many grasps hold.
class ScoreCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir;
    render::write_mesh(render::make_box({0.03, 0.05, 0.04}), *dir_ / "box.stl");
    const auto r = run_graspscope("sample " + quoted(*dir_ / "box.stl") +
                                  " --grasps 30 --gripper-width 0.08 --max-depth-offset 0.02 "
                                  "--seed 5 --out " +
                                  quoted(*dir_ / "sampled") + " --dataset " + quoted(*dir_ / "ds"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path path(const std::string& name) { return *dir_ / name; }
  static testing::ScratchDir* dir_;
};
testing::ScratchDir* ScoreCommand::dir_ = nullptr;

TEST_F(ScoreCommand, AnalyticDistributionsAreTheSamplesBinned) {
  const auto r = run_graspscope("score " + quoted(path("sampled/grasps.json")) + " --scene " +
                                quoted(path("sampled/scene.yaml")) + " --seed 5 --out " +
                                quoted(path("analytic")) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["grasps"], 30);
  // Independently: bin each perturbation's epsilon (collisions and zeros in class 0), share
  // per class, E = p . z; the robust epsilon is the samples' mean; the dataset's metric is it
  // times collision_free.
  const auto check =
      testing::run_python(R"(
import sys, json, numpy as np
q = json.load(open(sys.argv[1]))
assert q["schema"] == "graspscope.qualities/1" and q["scorer"]["kind"] == "analytic"
edges = np.array(q["scorer"]["bin_edges"])
z = np.array(q["class_values"])
assert np.allclose(z, [0, 0.2, 0.4, 0.6, 0.8, 1.0])
robust = np.load(sys.argv[2] + "/tensors/robust_ferrari_canny_00000.npz")["arr_0"]
nominal = np.load(sys.argv[2] + "/tensors/ferrari_canny_00000.npz")["arr_0"]
free = np.load(sys.argv[2] + "/tensors/collision_free_00000.npz")["arr_0"]
held = 0
for i, g in enumerate(q["grasps"]):
    a = g["analytic"]
    eps = np.array(a["samples"]["epsilon"]); hit = np.array(a["samples"]["in_collision"])
    assert len(eps) == 25
    k = np.where(hit | (eps <= 0), 0, 1 + np.searchsorted(edges, eps, side="right"))
    p = np.bincount(k, minlength=6) / 25.0
    assert np.allclose(g["p"], p, atol=1e-12), (i, g["p"], p)
    assert abs(g["expected_quality"] - p @ z) < 1e-12
    assert g["class"] == int(np.argmax(p))
    assert abs(a["robust_epsilon"] - eps.mean()) < 1e-12
    assert abs(robust[i] - a["robust_epsilon"] * free[i]) < 1e-6
    assert abs(nominal[i] - a["epsilon"] * free[i]) < 1e-6
    held += g["expected_quality"] > 0
assert held >= 10, held
print("ok")
)",
                          quoted(path("analytic/qualities.json")) + " " + quoted(path("ds")));
  EXPECT_EQ(check.out, "ok\n") << check.err;
  EXPECT_TRUE(fs::exists(path("analytic/manifest.json")));
  EXPECT_TRUE(fs::exists(path("analytic/qualities.png")));  // depth.npy lies beside grasps.json
}

TEST_F(ScoreCommand, BinsFromALabelsRunOrAnAudit) {
  // Edges binned from the dataset's own metric, then used to score the same grasps.
  const auto bins =
      run_graspscope("bins " + quoted(path("ds/tensors/robust_ferrari_canny_00000.npz")) +
                     " --method jenks --json");
  ASSERT_EQ(bins.exit_code, 0) << bins.err;
  testing::write_text(path("bins.json"), bins.out);
  const auto edges = nlohmann::json::parse(bins.out)["edges"];
  const auto r = run_graspscope("score " + quoted(path("sampled/grasps.json")) + " --scene " +
                                quoted(path("sampled/scene.yaml")) + " --bins-file " +
                                quoted(path("bins.json")) + " --out " + quoted(path("rebinned")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto q_json = nlohmann::json::parse(testing::read_text(path("rebinned/qualities.json")));
  EXPECT_EQ(q_json["scorer"]["bin_edges"], edges);
  const auto audit = run_graspscope("audit " + quoted(path("ds")) + " --method percentile --out " +
                                    quoted(path("audit")));
  ASSERT_EQ(audit.exit_code, 0) << audit.err;
  const auto from_audit =
      run_graspscope("score " + quoted(path("sampled/grasps.json")) + " --scene " +
                     quoted(path("sampled/scene.yaml")) + " --bins-file " +
                     quoted(path("audit/audit.json")) + " --out " + quoted(path("audited")));
  EXPECT_EQ(from_audit.exit_code, 0) << from_audit.err;
  const auto bad =
      run_graspscope("score " + quoted(path("sampled/grasps.json")) + " --scene " +
                     quoted(path("sampled/scene.yaml")) + " --bins-file " +
                     quoted(path("sampled/grasps.json")) + " --out " + quoted(path("bad")));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("holds no bin edges"), std::string::npos) << bad.err;
}

TEST_F(ScoreCommand, PredictionsFileGoesThroughTheSoftmax) {
  const auto make = testing::run_python(
      R"(
import sys, json, numpy as np
ids = [g["id"] for g in json.load(open(sys.argv[1]))["grasps"]]
rng = np.random.default_rng(1)
logits = rng.normal(size=(len(ids), 6))
with open(sys.argv[2], "w") as f:
    f.write("id," + ",".join("l%d" % k for k in range(6)) + "\n")
    for i in reversed(range(len(ids))):  # any order: matched by id
        f.write("%d,%s\n" % (ids[i], ",".join(repr(v) for v in logits[i])))
p = np.exp(logits) / np.exp(logits).sum(axis=1, keepdims=True)
np.save(sys.argv[3], p @ np.linspace(0, 1, 6))
)",
      quoted(path("sampled/grasps.json")) + " " + quoted(path("logits.csv")) + " " +
          quoted(path("expected.npy")));
  ASSERT_EQ(make.exit_code, 0) << make.err;
  const auto r = run_graspscope("score " + quoted(path("sampled/grasps.json")) + " --predictions " +
                                quoted(path("logits.csv")) + " --out " + quoted(path("predicted")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto check = testing::run_python(
      R"(
import sys, json, numpy as np
q = json.load(open(sys.argv[1]))
e = np.array([g["expected_quality"] for g in q["grasps"]])
assert np.allclose(e, np.load(sys.argv[2]), atol=1e-12), (e, np.load(sys.argv[2]))
print("ok")
)",
      quoted(path("predicted/qualities.json")) + " " + quoted(path("expected.npy")));
  EXPECT_EQ(check.out, "ok\n") << check.err;
}

TEST_F(ScoreCommand, NetworkScoresTheDepthCrops) {
  const auto models = testing::run_command(
      "/usr/bin/python3 " + quoted(testing::source_dir() / "tests/sessions/make_quality_model.py") +
      " models " + quoted(path("")));
  ASSERT_EQ(models.exit_code, 0) << models.err;
  const auto r =
      run_graspscope("score " + quoted(path("sampled/grasps.json")) + " --model " +
                     quoted(path("six.onnx")) + " --batch 7 --out " + quoted(path("network")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto check = testing::run_python(R"(
import sys, json, numpy as np
q = json.load(open(sys.argv[1]))
assert q["scorer"]["kind"] == "network" and q["scorer"]["classes"] == 6
p = np.array([g["p"] for g in q["grasps"]])
assert p.shape == (30, 6) and np.allclose(p.sum(axis=1), 1)
assert np.allclose([g["expected_quality"] for g in q["grasps"]], p @ np.linspace(0, 1, 6))
assert p.std(axis=0).max() > 1e-4  # the crops differ, so do their scores
print("ok")
)",
                                         quoted(path("network/qualities.json")));
  EXPECT_EQ(check.out, "ok\n") << check.err;
  // A model whose input is named otherwise: one line naming the model and the name.
  const auto bad = run_graspscope("score " + quoted(path("sampled/grasps.json")) + " --model " +
                                  quoted(path("renamed.onnx")) + " --out " + quoted(path("bad")));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("renamed.onnx"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("depth_image"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_FALSE(fs::exists(path("bad")));
}

// --bins is the session file's scorer.analytic.bins: positive and ascending, refused as the file
// refuses them, before anything is read or written.
TEST(ScoreOptions, BinsFollowTheSessionFilesRule) {
  testing::ScratchDir dir;
  for (const auto& [bins, words] : std::vector<std::pair<std::string, std::string>>{
           {"0.002,0.001", "graspscope: error: --bins: expected ascending values\n"},
           {"0,0.001", "expected a number > 0, got 0"}}) {
    const auto r = run_graspscope("score " + quoted(dir / "grasps.json") + " --scene " +
                                  quoted(dir / "box.obj") + " --bins " + bins + " --out " +
                                  quoted(dir / "out"));
    EXPECT_EQ(r.exit_code, 2) << bins;
    EXPECT_NE(r.err.find(words), std::string::npos) << bins << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

}  // namespace
}  // namespace graspscope
