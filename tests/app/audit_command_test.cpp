// graspscope audit end to end on a dataset that `sample --dataset` wrote: audit.json, the
// report and figures, label shards read back with numpy against the printed edges, and bad
// datasets; on a small Dex-Net-style dataset numpy writes, the figures `graspscope figure`
// redraws from audit.json (the same bytes), the histogram's bars against numpy.histogram of the
// metric column, and redraws from files that cannot give them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/colormap.hpp"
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
  EXPECT_NE(report.find("class_samples.png"), std::string::npos);  // its caption names it
}

// Two shards of a Dex-Net-style dataset: the metric spread over every one of 100 bins (uniform
// and a bump), 30 % collisions (collision_free 0, metric 0), depth images.
void write_dex_net_dataset(const fs::path& dir) {
  const auto made = testing::run_python(R"(
import sys, os, numpy as np
d = sys.argv[1] + "/tensors"
os.makedirs(d)
rng = np.random.default_rng(8)
for shard, rows in enumerate((5000, 4000)):
    u = np.where(rng.random(rows) < 0.7, rng.random(rows), np.clip(rng.normal(0.6, 0.1, rows), 0, 1))
    metric = (0.0005 + 0.004 * u).astype(np.float32)
    free = (rng.random(rows) > 0.3).astype(np.uint8)
    metric[free == 0] = 0
    np.savez_compressed(d + "/robust_ferrari_canny_%05d.npz" % shard, metric)
    np.savez_compressed(d + "/collision_free_%05d.npz" % shard, free)
    np.savez_compressed(d + "/depth_ims_tf_table_%05d.npz" % shard,
                        (0.6 + 0.1 * rng.random((rows, 32, 32, 1))).astype(np.float32))
)",
                                        quoted(dir));
  ASSERT_EQ(made.exit_code, 0) << made.err;
}

// The heights in pixels of the histogram's blue bars at the middle of each of its bins: the bars
// span from the first bin's left edge to the last's right edge along the row above the x axis.
std::vector<int> bar_heights(const overlays::PngImage& image, std::size_t bins) {
  const overlays::Rgb blue = overlays::tab10(0);
  const auto is_blue = [&](int x, int y) {
    const overlays::Rgb p = image.at(x, y);
    return std::abs(p.r - blue.r) + std::abs(p.g - blue.g) + std::abs(p.b - blue.b) < 30;
  };
  int row = -1;
  for (int y = image.height - 1; y >= 0 && row < 0; --y) {
    int count = 0;
    for (int x = 0; x < image.width; ++x) count += is_blue(x, y);
    if (count > image.width / 3) row = y;
  }
  int first = -1, last = -1;
  for (int x = 0; x < image.width && row >= 0; ++x)
    if (is_blue(x, row)) last = x, first = first < 0 ? x : first;
  std::vector<int> heights;
  for (std::size_t i = 0; i < bins && first >= 0; ++i) {
    const int x = static_cast<int>(first + (i + 0.5) * (last + 1 - first) / bins);
    int top = row;
    while (top > 0 && is_blue(x, top - 1)) --top;
    heights.push_back(row + 1 - top);
  }
  return heights;
}

TEST(AuditCommand, FiguresRedrawFromAuditJsonAsTheAuditDrewThem) {
  testing::ScratchDir dir;
  write_dex_net_dataset(dir / "ds");
  const auto r = run_graspscope("audit " + quoted(dir / "ds") + " --out " + quoted(dir / "audit"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Each figure again from audit.json (or its folder) with the same style: the same bytes.
  for (const auto& [kind, file] :
       std::vector<std::pair<std::string, std::string>>{{"histogram", "metric_histogram.png"},
                                                        {"edges", "method_edges.png"},
                                                        {"counts", "class_counts.png"},
                                                        {"samples", "class_samples.png"}}) {
    const fs::path again = dir / (kind + ".png");
    const auto redrawn =
        run_graspscope("figure " + kind + " --in " +
                       quoted(dir / (kind == "counts" ? "audit" : "audit/audit.json")) + " --out " +
                       quoted(again));
    ASSERT_EQ(redrawn.exit_code, 0) << kind << ": " << redrawn.err;
    EXPECT_TRUE(read_file(again) == read_file(dir / "audit" / file)) << kind;
  }
  // The histogram is numpy's over the metric of the grasps not in collision.
  const auto check =
      testing::run_python(R"(
import sys, json, numpy as np
d = sys.argv[1] + "/tensors/"
m = np.concatenate([np.load(d + "robust_ferrari_canny_%05d.npz" % s)["arr_0"] for s in (0, 1)])
c = np.concatenate([np.load(d + "collision_free_%05d.npz" % s)["arr_0"] for s in (0, 1)])
counts, edges = np.histogram(m[c != 0].astype(np.float64), bins=100)
h = json.load(open(sys.argv[2]))["histogram"]
assert np.array_equal(np.array(h["counts"]), counts), (h["counts"], counts.tolist())
assert np.allclose(h["edges"], edges, rtol=1e-12, atol=0)
print(json.dumps(counts.tolist()))
)",
                          quoted(dir / "ds") + " " + quoted(dir / "audit/audit.json"));
  ASSERT_EQ(check.exit_code, 0) << check.err;
  const std::vector<double> counts = nlohmann::json::parse(check.out).get<std::vector<double>>();
  // The bars in the PNG are as high as numpy's counts, to a pixel or two.
  const std::vector<int> heights =
      bar_heights(overlays::read_png_image(dir / "audit/metric_histogram.png"), counts.size());
  ASSERT_EQ(heights.size(), counts.size());
  // Pixels a grasp and the x axis's cover of the bars' feet, fitted over all the bars by least
  // squares; each bar within 1.5 px of the line (under half a grasp's height).
  const double n = counts.size();
  double sc = 0, sh = 0, scc = 0, sch = 0;
  for (std::size_t i = 0; i < counts.size(); ++i)
    sc += counts[i], sh += heights[i], scc += counts[i] * counts[i], sch += counts[i] * heights[i];
  const double scale = (n * sch - sc * sh) / (n * scc - sc * sc), offset = (sh - scale * sc) / n;
  ASSERT_GT(scale, 3.0);
  EXPECT_LT(std::abs(offset), 3.0);
  for (std::size_t i = 0; i < counts.size(); ++i)
    EXPECT_NEAR(heights[i], offset + scale * counts[i], 1.5) << "bin " << i;
}

TEST(AuditCommand, RedrawsFromFilesThatCannotGiveThemExitTwoWithOneLine) {
  testing::ScratchDir dir;
  write_dex_net_dataset(dir / "ds");
  ASSERT_EQ(
      run_graspscope("audit " + quoted(dir / "ds") + " --out " + quoted(dir / "audit")).exit_code,
      0);
  testing::write_text(dir / "metrics.json", R"({"matrix": [[1, 0], [0, 1]]})");
  const auto without =
      testing::run_python(R"(
import sys, json
a = json.load(open(sys.argv[1]))
del a["histogram"]
json.dump(a, open(sys.argv[2], "w"))
)",
                          quoted(dir / "audit/audit.json") + " " + quoted(dir / "old.json"));
  ASSERT_EQ(without.exit_code, 0) << without.err;
  fs::rename(dir / "ds", dir / "moved");
  for (const auto& [arguments, expected] : std::vector<std::pair<std::string, std::string>>{
           {"histogram --in " + quoted(dir / "metrics.json"), "is not an audit.json"},
           {"confusion --in " + quoted(dir / "audit/audit.json"), "holds no confusion matrix"},
           {"histogram --in " + quoted(dir / "old.json"), "has no \"histogram\""},
           {"samples --in " + quoted(dir / "audit"), "is not there"},
           {"counts --in " + quoted(dir / "audit") + " --size 1 --font-size 24",
            "smallest width"}}) {
    const auto r = run_graspscope("figure " + arguments + " --out " + quoted(dir / "f.png"));
    EXPECT_EQ(r.exit_code, 2) << arguments;
    EXPECT_NE(r.err.find(expected), std::string::npos) << arguments << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "f.png")) << arguments;
  }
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
