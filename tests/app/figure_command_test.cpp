#include <gtest/gtest.h>

#include "graspscope/overlays/canvas.hpp"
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

// One small session, run once for every test here.
class FigureCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir;
    render::write_mesh(render::make_box({0.03, 0.04, 0.05}), *dir_ / "box.stl");
    write_text(*dir_ / "s.yaml",
               "scene:\n  objects:\n    - {mesh: box.stl, rotation_deg: 30}\n"
               "scorer:\n  analytic: {samples: 5}\n"
               "cem: {seeds: 30, samples: 15, iterations: 2}\n"
               "grasp_function: {step: 16, angles: 4}\n");
    const auto run =
        run_graspscope("run " + quoted(*dir_ / "s.yaml") + " --out " + quoted(*dir_ / "run"));
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string results() { return quoted(*dir_ / "run" / "results.json"); }
  static std::filesystem::path path(const std::string& name) { return *dir_ / name; }
  static ScratchDir* dir_;
};
ScratchDir* FigureCommand::dir_ = nullptr;

TEST_F(FigureCommand, RedrawsEveryKindAsTheRunDrewIt) {
  for (const std::string kind : {"grasps", "cem", "heatmap", "sampling", "crops"}) {
    const auto fig = run_graspscope("figure " + kind + " --in " + results() + " --out " +
                                    quoted(path(kind + ".png")));
    ASSERT_EQ(fig.exit_code, 0) << kind << ": " << fig.err;
    EXPECT_EQ(fig.out, path(kind + ".png").string() + "\n");
    // Same results, same style: the same bytes as the figure `run` wrote.
    EXPECT_EQ(read_text(path(kind + ".png")), read_text(path("run") / (kind + ".png"))) << kind;
  }
}

TEST_F(FigureCommand, GraspsOnTheColourImageAndGlyphOptions) {
  auto fig = run_graspscope("figure grasps --on-color --in " + results() + " --out " +
                            quoted(path("on_color.png")));
  ASSERT_EQ(fig.exit_code, 0) << fig.err;
  EXPECT_EQ(read_text(path("on_color.png")), read_text(path("run") / "grasps_color.png"));
  fig = run_graspscope(
      "figure grasps --class-labels --center-markers --no-axis-line "
      "--glyph-scale 1.5 --line-width 1 --in " +
      results() + " --out " + quoted(path("styled.png")));
  ASSERT_EQ(fig.exit_code, 0) << fig.err;
  EXPECT_NE(read_text(path("styled.png")), read_text(path("run") / "grasps.png"));
}

TEST_F(FigureCommand, VectorOutputsRenderBack) {
  for (const std::string kind : {"grasps", "cem", "heatmap", "sampling", "crops"}) {
    ASSERT_EQ(run_graspscope("figure " + kind + " --in " + results() + " --out " +
                             quoted(path(kind + ".svg")))
                  .exit_code,
              0);
    ASSERT_EQ(run_graspscope("figure " + kind + " --in " + results() + " --out " +
                             quoted(path(kind + ".pdf")))
                  .exit_code,
              0);
    EXPECT_EQ(read_text(path(kind + ".pdf")).rfind("%PDF-", 0), 0u);
    if (testing::run_command("command -v rsvg-convert").exit_code == 0) {
      const auto back = testing::run_command("rsvg-convert " + quoted(path(kind + ".svg")) +
                                             " -o " + quoted(path(kind + "-svg.png")));
      EXPECT_EQ(back.exit_code, 0) << back.err;
    }
    if (testing::run_command("command -v pdftoppm").exit_code == 0) {
      const auto back = testing::run_command("pdftoppm -png -r 50 " + quoted(path(kind + ".pdf")) +
                                             " " + quoted(path(kind + "-pdf")));
      EXPECT_EQ(back.exit_code, 0) << back.err;
    }
  }
}

TEST_F(FigureCommand, SizeAndDpiAreHonoured) {
  const auto fig = run_graspscope("figure cem --in " + results() + " --size 6 --dpi 100 --out " +
                                  quoted(path("cem6.png")));
  ASSERT_EQ(fig.exit_code, 0) << fig.err;
  EXPECT_NEAR(overlays::read_png_image(path("cem6.png")).width, 600, 3);
  // 7 pt text at the least (the default with --size) needs 3 in of height beside 8 in.
  ASSERT_EQ(run_graspscope("figure heatmap --in " + results() + " --size 8,3 --dpi 100 --out " +
                           quoted(path("h.png")))
                .exit_code,
            0);
  const auto h = overlays::read_png_image(path("h.png"));
  EXPECT_LE(h.height, 301);  // narrower than 8 in, so that it is no taller than 3 in
  EXPECT_LT(h.width, 800);
  EXPECT_FALSE(std::filesystem::exists(path(".graspscope-size-h.png")));
  // Held by the height: the CEM grid's legend and titles wrap onto more lines as it narrows, so
  // its height steps; the figure is the largest that is no taller than asked. (2 in no longer
  // holds its 7 pt text, which does not shrink: 3 in.)
  ASSERT_EQ(run_graspscope("figure cem --in " + results() + " --size 100,3 --dpi 100 --out " +
                           quoted(path("tall.png")))
                .exit_code,
            0);
  const auto tall = overlays::read_png_image(path("tall.png"));
  EXPECT_LE(tall.height, 301);
  EXPECT_GT(tall.height, 255);
  // The sampling figure by its width, the crops by their cells' size: both to the width asked.
  for (const std::string kind : {"sampling", "crops"}) {
    const auto sized = run_graspscope("figure " + kind + " --in " + results() +
                                      " --size 5 --dpi 100 --out " + quoted(path(kind + "5.png")));
    ASSERT_EQ(sized.exit_code, 0) << kind << ": " << sized.err;
    EXPECT_NEAR(overlays::read_png_image(path(kind + "5.png")).width, 500, 3) << kind;
  }
  ASSERT_EQ(run_graspscope("figure compare --in " + results() + " --in " + results() +
                           " --names analytic,again --cmap magma --out " + quoted(path("cmp.png")))
                .exit_code,
            0);
}

TEST_F(FigureCommand, IterationRangeAndIdsChangeTheGraspsFigure) {
  // The run has the seeds and 2 iterations: --iteration 2 is the default's last one.
  auto draw = [](const std::string& args, const std::string& name) {
    const auto fig =
        run_graspscope("figure " + args + " --in " + results() + " --out " + quoted(path(name)));
    EXPECT_EQ(fig.exit_code, 0) << args << ": " << fig.err;
    return read_text(path(name));
  };
  const std::string last = draw("grasps", "g.png");
  EXPECT_EQ(draw("grasps --iteration 2", "g2.png"), last);
  EXPECT_NE(draw("grasps --iteration 0", "g0.png"), last);
  EXPECT_EQ(draw("grasps --vmin 0 --vmax 1", "g01.png"), last);
  EXPECT_NE(draw("grasps --vmin 0.1 --vmax 0.6", "gv.png"), last);
  EXPECT_NE(draw("grasps --auto-range", "ga.png"), last);
  EXPECT_NE(draw("grasps --ids", "gi.png"), last);
  for (const std::string kind : {"cem", "compare"}) {
    const std::string in = kind == "compare" ? " --in " + results() : "";
    EXPECT_NE(draw(kind + in + " --auto-range --ids", kind + "-a.png"),
              draw(kind + in, kind + "-d.png"));
  }
}

TEST_F(FigureCommand, SeedsColouredByClass) {
  for (const std::string size : {"", " --size column"}) {
    const auto fig = run_graspscope("figure seeds" + size + " --in " + results() + " --out " +
                                    quoted(path("seeds.png")));
    ASSERT_EQ(fig.exit_code, 0) << fig.err;
    EXPECT_NE(read_text(path("seeds.png")), read_text(path("run") / "grasps.png"));
  }
}

TEST_F(FigureCommand, GraspsOfAScoreFolderRedrawItsQualitiesFigure) {
  ASSERT_EQ(run_graspscope("sample " + quoted(*dir_ / "box.stl") + " --grasps 20 --out " +
                           quoted(path("sampled")))
                .exit_code,
            0);
  const auto score = run_graspscope("score " + quoted(path("sampled") / "grasps.json") +
                                    " --scene " + quoted(path("sampled") / "scene.yaml") +
                                    " --samples 3 --out " + quoted(path("scored")));
  ASSERT_EQ(score.exit_code, 0) << score.err;
  const std::string in = quoted(path("scored") / "qualities.json");
  // At score's own style (100 dpi), the same bytes as the qualities.png it wrote.
  auto fig =
      run_graspscope("figure grasps --dpi 100 --in " + in + " --out " + quoted(path("q.png")));
  ASSERT_EQ(fig.exit_code, 0) << fig.err;
  EXPECT_EQ(read_text(path("q.png")), read_text(path("scored") / "qualities.png"));
  fig = run_graspscope("figure grasps --size column --ids --auto-range --in " + in + " --out " +
                       quoted(path("qc.png")));
  ASSERT_EQ(fig.exit_code, 0) << fig.err;
  EXPECT_NEAR(overlays::read_png_image(path("qc.png")).width, 3.5 * 150, 2);
  // Without the depth image beside it, there is nothing to draw on: exit 2, one line.
  std::filesystem::remove(path("scored") / "depth.npy");
  const auto bad = run_graspscope("figure grasps --in " + in + " --out " + quoted(path("x.png")));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("depth.npy: is missing"), std::string::npos) << bad.err;
  EXPECT_EQ(bad.err.find('\n'), bad.err.size() - 1) << bad.err;
}

TEST_F(FigureCommand, BadRequestsAreExitTwoWithOneLine) {
  auto expect_bad = [](const std::string& args, const std::string& fragment) {
    const auto r = run_graspscope(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  };
  expect_bad("figure compare --in " + results() + " --out " + quoted(path("c.png")),
             "compare draws two runs or more");
  expect_bad("figure cem --in " + results() + " --cmap nope --out " + quoted(path("c.png")),
             "nope");
  expect_bad("figure cem --in " + results() + " --out " + quoted(path("c.gif")), "c.gif");
  expect_bad("figure cem --in " + results() + " --size 3,1 --out " + quoted(path("c.png")),
             "size: the figure's text and margins do not fit 3 x 1 in; the smallest size that "
             "holds them is");
  // A tenth of an inch drew a tiny PNG: sizes are 1 to 100 inches.
  expect_bad("figure cem --in " + results() + " --size 0.1 --out " + quoted(path("c.png")),
             "--size: each side is 1 to 100 inches, got 0.1");
  expect_bad("figure cem --in " + results() + " --size page --out " + quoted(path("c.png")),
             "--size: expected column, text, W or W,H in inches, got 'page'");
  expect_bad("figure grasps --iteration 3 --in " + results() + " --out " + quoted(path("c.png")),
             "--iteration 3 is out of range: the run has iterations 0 (the seeds) to 2");
  expect_bad("figure cem --iteration 1 --in " + results() + " --out " + quoted(path("c.png")),
             "--iteration: only the grasps figure");
  expect_bad(
      "figure grasps --vmin 0.6 --vmax 0.2 --in " + results() + " --out " + quoted(path("c.png")),
      "needs vmin < vmax");
  expect_bad(
      "figure grasps --vmin 0.2 --auto-range --in " + results() + " --out " + quoted(path("c.png")),
      "--auto-range fits the colour range to the data");
  write_text(path("other.json"), "{\"schema\": \"graspscope.audit/1\"}");
  expect_bad("figure cem --in " + quoted(path("other.json")) + " --out " + quoted(path("c.png")),
             "not a session's results.json");
  write_text(path("partial.json"), "{\"schema\": \"graspscope.results/1\"}");
  expect_bad("figure cem --in " + quoted(path("partial.json")) + " --out " + quoted(path("c.png")),
             "not a complete graspscope.results/1 file");
  EXPECT_FALSE(std::filesystem::exists(path("c.png")));
  EXPECT_FALSE(std::filesystem::exists(path(".graspscope-size-c.png")));
}

// A `sample` folder's grasps.json redraws the sampling figure `sample` drew, from its depth.npy
// and sampler_edges.npy; the uniform sampler's has no stages to draw.
TEST_F(FigureCommand, SamplingFromASampleFolder) {
  const auto sample = run_graspscope("sample " + quoted(*dir_ / "box.stl") + " --grasps 20 --out " +
                                     quoted(path("sample")));
  ASSERT_EQ(sample.exit_code, 0) << sample.err;
  const auto fig = run_graspscope("figure sampling --in " + quoted(path("sample") / "grasps.json") +
                                  " --out " + quoted(path("from_sample.png")));
  ASSERT_EQ(fig.exit_code, 0) << fig.err;
  EXPECT_EQ(read_text(path("from_sample.png")), read_text(path("sample") / "sampling.png"));
  const auto column = run_graspscope("figure sampling --size column --in " +
                                     quoted(path("sample") / "grasps.json") + " --out " +
                                     quoted(path("from_sample.svg")));
  ASSERT_EQ(column.exit_code, 0) << column.err;
  const auto uniform =
      run_graspscope("sample " + quoted(*dir_ / "box.stl") +
                     " --sampler uniform --uniform-step 40 --out " + quoted(path("uniform")));
  ASSERT_EQ(uniform.exit_code, 0) << uniform.err;
  const auto bad =
      run_graspscope("figure sampling --in " + quoted(path("uniform") / "grasps.json") + " --out " +
                     quoted(path("uniform.png")));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("made by the uniform sampler, which has no stages to draw"),
            std::string::npos)
      << bad.err;
  EXPECT_EQ(bad.err.find('\n'), bad.err.size() - 1) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(path("uniform.png")));
  std::filesystem::remove(path("sample") / "sampler_edges.npy");
  const auto missing =
      run_graspscope("figure sampling --in " + quoted(path("sample") / "grasps.json") + " --out " +
                     quoted(path("missing.png")));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no sampler_edges.npy beside it"), std::string::npos) << missing.err;
  EXPECT_EQ(missing.err.find('\n'), missing.err.size() - 1) << missing.err;
}

// The heatmap, crops, sampling and section at a size too small for their 7 pt text: exit 2, one
// line naming the least width, nothing written.
TEST_F(FigureCommand, MapsAtASizeTooSmallNameTheLeastWidth) {
  for (const std::string kind : {"heatmap", "crops", "sampling", "section"}) {
    const auto r = run_graspscope("figure " + kind + " --size 1 --in " + results() + " --out " +
                                  quoted(path("small.png")));
    EXPECT_EQ(r.exit_code, 2) << kind;
    EXPECT_NE(r.err.find("the smallest width that holds them is"), std::string::npos)
        << kind << ": " << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(path("small.png"))) << kind;
  }
}

// The section's cells are the saved grids' values along the line, as numpy reads the .npy files:
// the row through the smoothed peak by default, a row or a column asked for.
TEST_F(FigureCommand, SectionDrawsTheGridsValuesAlongItsLine) {
  const std::string check = R"(
import json, math, sys
import numpy as np
folder, summary = sys.argv[1], json.load(sys.stdin)
results = json.load(open(folder + "/results.json"))["grasp_function"]
raw = np.load(folder + "/grasp_function_raw.npy")
smoothed = np.load(folder + "/grasp_function_smoothed.npy")
s = summary["section"]
if sys.argv[2] == "peak":
    peak = results["smoothed_peak"]["pixel"]
    assert s["along"] == "row" and s["index"] == round((peak[1] - results["origin"][1]) / results["step"]), s["index"]
along = s["along"] == "row"
line_raw = raw[s["index"], :] if along else raw[:, s["index"]]
line_smoothed = smoothed[s["index"], :] if along else smoothed[:, s["index"]]
cells = np.arange(len(line_raw)) * results["step"] + results["origin"][0 if along else 1]
assert np.allclose(s["position"], cells), (s["position"][:3], cells[:3])
for drawn, grid in ((s["raw"], line_raw), (s["smoothed"], line_smoothed)):
    assert len(drawn) == len(grid)
    for d, g in zip(drawn, grid):
        assert (d is None and math.isnan(g)) or d == g, (d, g)
print("ok", s["along"], s["index"], len(grid))
)";
  for (const auto& [options, mode] :
       {std::pair{"", "peak"}, std::pair{" --row 1", "row"}, std::pair{" --column 2", "column"}}) {
    const auto fig = run_graspscope("figure section --json" + std::string(options) + " --in " +
                                    results() + " --out " + quoted(path("section.png")));
    ASSERT_EQ(fig.exit_code, 0) << fig.err;
    write_text(path("section.json"), fig.out);
    const auto py = testing::run_python(
        check, quoted(*dir_ / "run") + " " + mode + " < " + quoted(path("section.json")));
    EXPECT_EQ(py.exit_code, 0) << options << ": " << py.err;
    EXPECT_EQ(py.out.rfind("ok", 0), 0u) << py.out;
  }
  auto bad = run_graspscope("figure section --row 999 --in " + results() + " --out " +
                            quoted(path("bad.png")));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("row 999 is outside the grasp function's"), std::string::npos) << bad.err;
  EXPECT_EQ(bad.err.find('\n'), bad.err.size() - 1) << bad.err;
  bad = run_graspscope("figure section --row 1 --column 1 --in " + results() + " --out " +
                       quoted(path("bad.png")));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("excludes"), std::string::npos) << bad.err;
  bad = run_graspscope("figure section --row -3 --in " + results() + " --out " +
                       quoted(path("bad.png")));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err.find('\n'), bad.err.size() - 1) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(path("bad.png")));
}

}  // namespace
}  // namespace graspscope
