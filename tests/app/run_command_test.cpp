#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "graspscope/render/mesh_io.hpp"
#include "graspscope/render/primitives.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

using testing::quoted;
using testing::read_text;
using testing::run_graspscope;
using testing::ScratchDir;
using testing::write_text;

// Two boxes, a small CEM and a coarse grasp function: a whole session in about a second.
std::string small_session(const std::string& extra = "",
                          const std::string& scorer = "scorer:\n  analytic: {samples: 5}\n") {
  return "scene:\n  objects:\n"
         "    - {mesh: box.stl, offset: [-0.06, 0.0], rotation_deg: 20}\n"
         "    - {mesh: box.stl, offset: [0.07, 0.03]}\n" +
         scorer +
         "cem: {seeds: 40, samples: 20, iterations: 2}\n"
         "grasp_function: {step: 16, angles: 4}\n" +
         extra;
}

void write_scene(const ScratchDir& dir, const std::string& session) {
  render::write_mesh(render::make_box({0.03, 0.04, 0.05}), dir / "box.stl");
  write_text(dir / "s.yaml", session);
}

TEST(RunCommand, WritesResultsFiguresAndAReport) {
  ScratchDir dir;
  write_scene(dir, small_session("outputs: {formats: [png, svg, pdf]}\n"
                                 "compare: {enabled: true, name: nominal, analytic: {samples: 1, "
                                 "grasp_sigma_t: 0, grasp_sigma_r: 0, object_sigma_t: 0, "
                                 "object_sigma_r: 0, friction_sigma: 0}}\n"));
  const auto run =
      run_graspscope("run " + quoted(dir / "s.yaml") + " --out " + quoted(dir / "out"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, (dir / "out" / "report.html").string() + "\n");
  const auto check = testing::run_python(R"(
import sys, json, numpy as np
d = sys.argv[1]
r = json.load(open(d + "/results.json"))
assert r["schema"] == "graspscope.results/1"
assert r["seed"] == 0
its = r["iterations"]
assert [i["index"] for i in its] == [0, 1, 2]
assert [len(i["candidates"]) for i in its] == [40, 20, 20]
assert [sum(c["elite"] for c in i["candidates"]) for i in its] == [10, 5, 0]
assert [len(i["gmm"]["weights"]) if i["gmm"] else 0 for i in its] == [4, 2, 0]
for i in its:
    for c in i["candidates"]:
        p = np.array(c["distribution"])
        assert len(p) == 6 and abs(p.sum() - 1) < 1e-12
        assert abs(c["expected"] - p @ np.linspace(0, 1, 6)) < 1e-12
        assert c["class"] == int(np.argmax(p))
final = its[-1]["candidates"]
best = max(final, key=lambda c: (c["expected"], -c["id"]))
assert r["best"]["id"] == best["id"] and r["best"]["iteration"] == 2
# The elites of each fitted iteration are its best quarter.
for i in its[:-1]:
    e = sorted(c["expected"] for c in i["candidates"] if c["elite"])
    rest = [c["expected"] for c in i["candidates"] if not c["elite"]]
    assert min(e) >= max(rest)
g = r["grasp_function"]
raw = np.load(d + "/" + g["files"]["raw"])
assert raw.shape == (g["rows"], g["cols"]), raw.shape
sm = np.load(d + "/" + g["files"]["smoothed"])
assert np.nanmax(raw) == g["raw_peak"]["expected"]
assert abs(np.nanmax(sm) - g["smoothed_peak"]["expected"]) < 1e-12
m = json.load(open(d + "/manifest.json"))
paths = {a["path"] for a in m["artifacts"]}
for f in ["results.json", "report.html", "cem.png", "cem.svg", "cem.pdf", "grasps.svg", "heatmap.pdf", "sampling.svg", "sampling.pdf", "crops.svg", "crops.pdf", "timings.json"]:
    assert f in paths, f
t = json.load(open(d + "/timings.json"))
assert {s["stage"] for s in t["stages"]} >= {"scene", "render", "sample", "score", "cem", "grasp_function", "figures", "report"}
# The second scorer ran from the same seeds; the nominal metric's distributions are one-hot.
c = r["comparison"]
assert c["scorer"]["name"] == "nominal" and r["scorer"]["name"] == "analytic"
assert [len(i["candidates"]) for i in c["iterations"]] == [40, 20, 20]
assert [x["grasp"] for x in c["iterations"][0]["candidates"]] == [x["grasp"] for x in its[0]["candidates"]]
for i in c["iterations"]:
    for x in i["candidates"]:
        assert sorted(x["distribution"]) == [0, 0, 0, 0, 0, 1], x["distribution"]
assert "compare.png" in paths and "compare.svg" in paths
print("ok")
)",
                                         quoted(dir / "out"));
  EXPECT_EQ(check.out, "ok\n") << check.err;
  // report.html is the viewer with the session embedded: the same candidates as results.json,
  // and every image inline (no file beside it is needed).
  const auto report = testing::run_python(R"(
import sys, json, re
d = sys.argv[1]
page = open(d + "/report.html").read()
data = json.loads(re.search(r'<script type="application/json" id="graspscope-data">(.*?)</script>', page, re.S).group(1))
view = data["answers"]["runs/0000000000000000/session"]
r = json.load(open(d + "/results.json"))
assert data["start"] == "session/0000000000000000"
assert [c["id"] for c in view["runs"][0]["iterations"][-1]["candidates"]] == [c["id"] for c in r["iterations"][-1]["candidates"]]
assert view["runs"][0]["best"]["id"] == r["best"]["id"]
assert view["images"]["depth"].startswith("data:image/png;base64,")
assert {f["file"] for f in view["figures"]} >= {"grasps.png", "cem.png", "heatmap.png", "crops.png"}
assert all(f["src"].startswith("data:image/") for f in view["figures"])
assert 'src="' not in page.split("<script")[0]  # nothing loaded from beside it
print("ok")
)",
                                          quoted(dir / "out"));
  EXPECT_EQ(report.out, "ok\n") << report.err;
}

// Seeds from the uniform sampler: cem.seeds random centres, counted on and off the objects, and
// the report drawn without a sampling figure.
TEST(RunCommand, UniformSeedsRunTheCem) {
  ScratchDir dir;
  write_scene(dir, small_session("sampler: {kind: uniform, uniform: {grid: false}}\n"));
  const auto run =
      run_graspscope("run " + quoted(dir / "s.yaml") + " --out " + quoted(dir / "out"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out/sampling.png"));
  const auto check = testing::run_python(R"(
import sys, json, numpy as np
d = sys.argv[1]
r = json.load(open(d + "/results.json"))
seeds = r["iterations"][0]["candidates"]
mask = np.load(d + "/mask.npy")
on = sum(mask[int(round(c["grasp"]["center"][1])), int(round(c["grasp"]["center"][0]))] > 0 for c in seeds)
assert r["sampler"]["sampler"] == "uniform" and r["sampler"]["grasps"] == 40 == len(seeds)
assert r["sampler"]["on_object"] == on, (r["sampler"], on)
assert r["session"]["sampler"]["kind"] == "uniform"
print("ok")
)",
                                         quoted(dir / "out"));
  EXPECT_EQ(check.out, "ok\n") << check.err;
}

// Two boxes cannot give 1000 seeds: the run goes on with what the sampler gave, and says so on
// stderr and in results.json's warnings, naming the stage that ran dry.
TEST(RunCommand, ASeedShortfallIsAWarning) {
  ScratchDir dir;
  write_scene(dir,
              "scene:\n  objects:\n    - {mesh: box.stl}\n"
              "cem: {seeds: 1000, samples: 10, iterations: 1}\n"
              "grasp_function: {enabled: false}\ncompare: {enabled: false}\n");
  const auto run =
      run_graspscope("run " + quoted(dir / "s.yaml") + " --out " + quoted(dir / "out"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto results = nlohmann::json::parse(read_text(dir / "out/results.json"));
  const std::size_t seeds = results["iterations"][0]["candidates"].size();
  ASSERT_LT(seeds, 1000u);
  const std::string line = "cem.seeds: " + std::to_string(seeds) +
                           " of 1000 antipodal grasps asked; the sampler ran dry: ";
  std::vector<std::string> found;
  for (const auto& w : results["warnings"])
    if (w.get<std::string>().rfind(line, 0) == 0) found.push_back(w);
  ASSERT_EQ(found.size(), 1u) << results["warnings"];
  EXPECT_NE(run.err.find("graspscope: warning: " + found[0] + "\n"), std::string::npos) << run.err;
}

TEST(RunCommand, TheSameSessionAndSeedGiveTheSameResultsBytes) {
  ScratchDir dir;
  write_scene(dir, small_session());
  const std::string base = "run " + quoted(dir / "s.yaml") + " --out ";
  ASSERT_EQ(run_graspscope(base + quoted(dir / "a")).exit_code, 0);
  ASSERT_EQ(run_graspscope(base + quoted(dir / "b")).exit_code, 0);
  ASSERT_EQ(run_graspscope(base + quoted(dir / "c") + " --seed 7").exit_code, 0);
  EXPECT_EQ(read_text(dir / "a/results.json"), read_text(dir / "b/results.json"));
  EXPECT_EQ(read_text(dir / "a/cem.png"), read_text(dir / "b/cem.png"));
  EXPECT_EQ(read_text(dir / "a/report.html"), read_text(dir / "b/report.html"));
  EXPECT_NE(read_text(dir / "a/results.json"), read_text(dir / "c/results.json"));
  EXPECT_EQ(nlohmann::json::parse(read_text(dir / "c/results.json"))["seed"], 7);
}

TEST(RunCommand, OneThreadAndTwoGiveTheSameResultsBytes) {
  ScratchDir dir;
  write_scene(dir, small_session());
  const std::string base = "run " + quoted(dir / "s.yaml") + " --out ";
  ASSERT_EQ(run_graspscope(base + quoted(dir / "one") + " --threads 1").exit_code, 0);
  ASSERT_EQ(run_graspscope(base + quoted(dir / "two") + " --threads 2").exit_code, 0);
  const std::string one = read_text(dir / "one/results.json");
  EXPECT_GT(one.size(), 1000u);
  EXPECT_TRUE(one == read_text(dir / "two/results.json"));
  // The same files, every one the same bytes (the figures are drawn on all cores), but the
  // stages' seconds.
  auto names_in = [](const std::filesystem::path& folder) {
    std::set<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(folder))
      names.insert(entry.path().filename().string());
    return names;
  };
  EXPECT_EQ(names_in(dir / "one"), names_in(dir / "two"));
  std::size_t compared = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "one")) {
    const std::string name = entry.path().filename().string();
    if (name == "timings.json") continue;
    EXPECT_TRUE(read_text(entry.path()) == read_text(dir / "two" / name)) << name;
    ++compared;
  }
  EXPECT_GE(compared, 15u);
}

TEST(RunCommand, ABadSessionIsExitTwoWithOneLineAndNothingWritten) {
  ScratchDir dir;
  write_scene(dir, small_session("cem: {seeds: 10}\n"));  // a second cem section
  auto run = run_graspscope("run " + quoted(dir / "s.yaml") + " --out " + quoted(dir / "out"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(":9: cem: given twice"), std::string::npos) << run.err;
  write_scene(dir, small_session() + "outputs: {dpi: lots}\n");
  run = run_graspscope("run " + quoted(dir / "s.yaml") + " --out " + quoted(dir / "out"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "graspscope: error: " + (dir / "s.yaml").string() +
                         ":9: outputs.dpi: expected an integer in [30, 1200], found 'lots'\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  write_scene(dir, "scene:\n  objects:\n    - {mesh: nowhere.stl}\n");
  run = run_graspscope("run " + quoted(dir / "s.yaml") + " --out " + quoted(dir / "out"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("nowhere.stl"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(RunCommand, AFailedStageIsExitOneNamingTheStage) {
  ScratchDir dir;
  // Jaws 2 mm apart fit around no edge pair of 3 cm boxes.
  write_scene(dir, small_session("gripper: {max_opening: 0.002}\n"));
  const auto run =
      run_graspscope("run " + quoted(dir / "s.yaml") + " --out " + quoted(dir / "out"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err.rfind("graspscope: failed: sample: no antipodal grasps: ", 0), 0u) << run.err;
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(RunCommand, NetworkAndPredictionsScorersRunTheirSessions) {
  ScratchDir dir;
  write_scene(dir, "");
  const auto models = testing::run_command(
      "/usr/bin/python3 " + quoted(testing::source_dir() / "tests/sessions/make_quality_model.py") +
      " models " + quoted(dir.path()));
  ASSERT_EQ(models.exit_code, 0) << models.err;
  // An ONNX network through the CEM and the grasp function, beside the analytic scorer.
  write_text(dir / "onnx.yaml",
             small_session("", "scorer: {kind: onnx, onnx: {model: six.onnx}}\n"));
  auto run = run_graspscope("run " + quoted(dir / "onnx.yaml") + " --out " + quoted(dir / "onnx"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  write_text(dir / "analytic.yaml", small_session());
  run =
      run_graspscope("run " + quoted(dir / "analytic.yaml") + " --out " + quoted(dir / "analytic"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto compare =
      run_graspscope("figure compare --in " + quoted(dir / "analytic/results.json") + " --in " +
                     quoted(dir / "onnx/results.json") + " --out " + quoted(dir / "compare.png"));
  EXPECT_EQ(compare.exit_code, 0) << compare.err;

  // Predictions for the seeds of a grasps.json, matched by id; no CEM iterations.
  const auto sampled = run_graspscope("sample " + quoted(dir / "box.stl") +
                                      " --grasps 12 --seed 3 --out " + quoted(dir / "sampled"));
  ASSERT_EQ(sampled.exit_code, 0) << sampled.err;
  const auto make =
      testing::run_python(R"(
import sys, json, numpy as np
g = json.load(open(sys.argv[1]))["grasps"]
rng = np.random.default_rng(4)
p = rng.random((len(g), 6)); p /= p.sum(axis=1, keepdims=True)
np.save(sys.argv[2], p)
)",
                          quoted(dir / "sampled/grasps.json") + " " + quoted(dir / "p.npy"));
  ASSERT_EQ(make.exit_code, 0) << make.err;
  write_text(dir / "predicted.yaml",
             "scene:\n  objects:\n    - {mesh: box.stl}\n"
             "sampler: {grasps: sampled/grasps.json}\n"
             "scorer: {kind: predictions, predictions: {file: p.npy}}\ncem: {iterations: 0}\n");
  run = run_graspscope("run " + quoted(dir / "predicted.yaml") + " --out " + quoted(dir / "pred"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("grasp_function: skipped"), std::string::npos) << run.err;
  const auto check = testing::run_python(R"(
import sys, json, numpy as np
o = json.load(open(sys.argv[1] + "/onnx/results.json"))
assert o["scorer"] == {"name": "onnx", "kind": "onnx", "classes": 6, "class_values": [0, 0.2, 0.4, 0.6, 0.8, 1.0]}, o["scorer"]
assert [len(i["candidates"]) for i in o["iterations"]] == [40, 20, 20]
assert o["grasp_function"] is not None
r = json.load(open(sys.argv[1] + "/pred/results.json"))
p = np.load(sys.argv[1] + "/p.npy")
c = r["iterations"][0]["candidates"]
assert len(r["iterations"]) == 1 and len(c) == 12
for x in c:
    assert np.allclose(x["distribution"], p[x["id"]], atol=1e-12), x["id"]
assert r["best"]["id"] == max(c, key=lambda x: (x["expected"], -x["id"]))["id"]
assert r["grasp_function"] is None
print("ok")
)",
                                         quoted(dir.path()));
  EXPECT_EQ(check.out, "ok\n") << check.err;
}

TEST(SessionCommand, DefaultsAreACompleteFileTheDocsShow) {
  const auto defaults = run_graspscope("session --defaults");
  ASSERT_EQ(defaults.exit_code, 0) << defaults.err;
  const std::string docs = read_text(testing::source_dir() / "docs/session.md");
  EXPECT_NE(docs.find("```yaml\n" + defaults.out + "```"), std::string::npos)
      << "docs/session.md must show `graspscope session --defaults` as it is";
  ScratchDir dir;
  write_text(dir / "d.yaml", defaults.out);
  // --check loads the meshes the file names (meshes/box.obj beside it).
  std::filesystem::create_directories(dir / "meshes");
  std::filesystem::copy_file(testing::source_dir() / "assets/meshes/box.obj",
                             dir / "meshes/box.obj");
  const auto check = run_graspscope("session --check " + quoted(dir / "d.yaml"));
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_NE(check.out.find("reg_covar: 0.01"), std::string::npos) << check.out;
  const auto bad = run_graspscope("session --check " + quoted(dir / "missing.yaml"));
  EXPECT_EQ(bad.exit_code, 2);
}

}  // namespace
}  // namespace graspscope
