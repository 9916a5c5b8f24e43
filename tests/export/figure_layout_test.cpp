// Every figure kind's page as drawn, at its own size and at a paper's column and text widths:
// each text box, panel, colour bar and legend the canvas recorded lies on the page and apart from
// the others (overlays::layout_problems), and at a paper's width no text is under 7 pt. The
// figures are drawn from the demo's saved session, through the writers `run` and `figure` use.
// Their SVG writes every text the canvas recorded as a <text> element (read back with Python's
// xml.etree) where the PNG puts it (rendered back by rsvg-convert), their PDF as text pdftotext
// extracts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "graspscope/core/json_file.hpp"
#include "graspscope/export/dataset_figures.hpp"
#include "graspscope/export/saved_session.hpp"
#include "graspscope/export/session_figures.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/figure_size.hpp"
#include "graspscope/overlays/page_layout.hpp"
#include "test_support.hpp"

namespace graspscope::exporting {
namespace {

namespace fs = std::filesystem;
using testing::quoted;
using testing::run_graspscope;
using testing::ScratchDir;

struct FigureKind {
  std::string name;
  std::function<void(const SavedSession&, const FigureStyle&, const fs::path&)> draw;
};

void draw_session_figure(SessionFigure figure, const SavedSession& saved, const FigureStyle& style,
                         const fs::path& out) {
  write_session_figure(figure, session_figure_data(saved), style, out);
}

// An audit of a dataset that `sample --dataset` wrote, and a confusion of two models on 6 classes:
// the folders the audit's and the confusion's figures are drawn from, made once.
const fs::path& dataset_outputs() {
  static const ScratchDir* const dir = [] {
    auto* d = new ScratchDir;
    const fs::path mesh = testing::source_dir() / "assets/meshes/box.obj";
    const auto sampled =
        run_graspscope("sample " + quoted(mesh) + " --grasps 400 --gripper-width 0.08 --out " +
                       quoted(*d / "sampled") + " --dataset " + quoted(*d / "ds"));
    EXPECT_EQ(sampled.exit_code, 0) << sampled.err;
    const auto audit =
        run_graspscope("audit " + quoted(*d / "ds") + " --out " + quoted(*d / "audit"));
    EXPECT_EQ(audit.exit_code, 0) << audit.err;
    const auto made = testing::run_python(R"(
import sys, numpy as np
rng = np.random.default_rng(3)
t = rng.integers(0, 6, 1500)
np.save(sys.argv[1] + "/truth.npy", t)
for name, spread in (("gudnt", 1.2), ("guant", 0.7)):
    p = np.clip(np.rint(t + rng.normal(0, spread, t.size)), 0, 5).astype(np.int64)
    np.save(sys.argv[1] + "/" + name + ".npy", p)
)",
                                          quoted(d->path()));
    EXPECT_EQ(made.exit_code, 0) << made.err;
    const auto confusion =
        run_graspscope("confusion --truth " + quoted(*d / "truth.npy") + " --pred " +
                       quoted(*d / "gudnt.npy") + " --pred2 " + quoted(*d / "guant.npy") +
                       " --names GUDNT,GUANT --out " + quoted(*d / "confusion"));
    EXPECT_EQ(confusion.exit_code, 0) << confusion.err;
    return d;
  }();
  return dir->path();
}

// A `sample` folder's grasps.json, read back (FigureLayout's set-up makes it).
const SavedSample* sample_ = nullptr;

std::vector<FigureKind> figure_kinds() {
  std::vector<FigureKind> kinds;
  for (const SessionFigure f : {SessionFigure::kGrasps, SessionFigure::kSampling,
                                SessionFigure::kCem, SessionFigure::kHeatmap, SessionFigure::kCrops,
                                SessionFigure::kSeeds, SessionFigure::kSection})
    kinds.push_back(
        {session_figure_name(f), [f](const auto& saved, const auto& style, const auto& out) {
           draw_session_figure(f, saved, style, out);
         }});
  kinds.push_back({"sampling from grasps.json",
                   [](const SavedSession&, const FigureStyle& style, const fs::path& out) {
                     write_sample_figure(*sample_, style, out);
                   }});
  kinds.push_back(
      {"compare", [](const SavedSession& saved, const FigureStyle& style, const fs::path& out) {
         ASSERT_TRUE(saved.comparison.has_value());
         write_comparison_figure(session_figure_data(saved),
                                 {saved.scorer_name, saved.comparison->first},
                                 {&saved.cem, &saved.comparison->second}, style, out);
       }});
  for (const DatasetFigure f :
       {DatasetFigure::kHistogram, DatasetFigure::kEdges, DatasetFigure::kCounts,
        DatasetFigure::kSamples, DatasetFigure::kConfusion, DatasetFigure::kDifferences})
    kinds.push_back({dataset_figure_name(f),
                     [f](const SavedSession&, const FigureStyle& style, const fs::path& out) {
                       redraw_dataset_figure(
                           f, dataset_outputs() / (is_audit_figure(f) ? "audit" : "confusion"),
                           style, out);
                     }});
  // The CEM figures' options: the colour range fitted to the data (its bar's longer label) and
  // the ids, drawn only where they have room; the grasps' fixed range.
  for (const SessionFigure f : {SessionFigure::kCem, SessionFigure::kGrasps, SessionFigure::kSeeds})
    kinds.push_back({std::string(session_figure_name(f)) + " --auto-range --ids",
                     [f](const SavedSession& saved, FigureStyle style, const fs::path& out) {
                       style.range.fit_to_data = true;
                       style.ids = f == SessionFigure::kCem;
                       draw_session_figure(f, saved, style, out);
                     }});
  kinds.push_back({"grasps --iteration 0 --vmin 0.1 --vmax 0.5",
                   [](const SavedSession& saved, FigureStyle style, const fs::path& out) {
                     style.iteration = 0;
                     style.range = {0.1, 0.5};
                     draw_session_figure(SessionFigure::kGrasps, saved, style, out);
                   }});
  kinds.push_back({"compare --auto-range --ids",
                   [](const SavedSession& saved, FigureStyle style, const fs::path& out) {
                     ASSERT_TRUE(saved.comparison.has_value());
                     style.range.fit_to_data = true;
                     style.ids = true;
                     write_comparison_figure(session_figure_data(saved),
                                             {saved.scorer_name, saved.comparison->first},
                                             {&saved.cem, &saved.comparison->second}, style, out);
                   }});
  return kinds;
}

struct PaperSize {
  std::string name;
  std::vector<double> size;  // empty: the figure's own
  double font_pt;            // 0: the figure's own sizes
};

const std::vector<PaperSize> kSizes{{"own size", {}, 0},
                                    {"column", {overlays::kColumnWidthIn}, overlays::kPaperFontPt},
                                    {"text", {overlays::kTextWidthIn}, overlays::kPaperFontPt}};

class FigureLayout : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir;
    const auto demo = run_graspscope("demo --out " + quoted(*dir_ / "demo"));
    ASSERT_EQ(demo.exit_code, 0) << demo.err;
    saved_ = new SavedSession(read_saved_session(*dir_ / "demo" / "results.json"));
    const auto sample =
        run_graspscope("sample " + quoted(testing::source_dir() / "assets/sessions/demo.yaml") +
                       " --out " + quoted(*dir_ / "sample"));
    ASSERT_EQ(sample.exit_code, 0) << sample.err;
    sample_ = new SavedSample(read_saved_sample(*dir_ / "sample" / "grasps.json"));
  }
  static void TearDownTestSuite() {
    delete sample_;
    delete saved_;
    delete dir_;
  }
  static ScratchDir* dir_;
  static SavedSession* saved_;
};
ScratchDir* FigureLayout::dir_ = nullptr;
SavedSession* FigureLayout::saved_ = nullptr;

TEST_F(FigureLayout, EveryKindAtEverySizeKeepsItsBoxesApartOnThePage) {
  for (const FigureKind& kind : figure_kinds()) {
    for (const PaperSize& paper : kSizes) {
      FigureStyle style;
      style.size = paper.size;
      style.font_pt = paper.font_pt;
      std::string file = kind.name + "-" + paper.name;
      for (char& c : file)
        if (c == ' ') c = '_';
      const fs::path out = *dir_ / (file + ".png");
      overlays::LayoutRecorder recorder;
      try {
        kind.draw(*saved_, style, out);
      } catch (const std::exception& e) {  // the other kinds and sizes still run
        ADD_FAILURE() << kind.name << " at " << paper.name << ": " << e.what();
        continue;
      }
      ASSERT_EQ(recorder.pages().size(), 1u) << kind.name;
      const overlays::PageLayout& page = recorder.pages().front();
      if (!paper.size.empty()) {
        const double width_pt = paper.size[0] * overlays::kPointsPerInch;
        EXPECT_NEAR(page.width_pt, width_pt, 0.005 * width_pt) << kind.name << " at " << paper.name;
      }
      for (const std::string& problem : overlays::layout_problems(page, paper.font_pt))
        ADD_FAILURE() << kind.name << " at " << paper.name << ": " << problem;
    }
  }
}

// The texts of an SVG's <text> elements, in document order.
constexpr char kSvgTexts[] = R"(
import json, sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
print(json.dumps([e.text or '' for e in root.iter('{http://www.w3.org/2000/svg}text')]))
)";

std::string without_spaces(std::string s) {
  std::erase_if(s, [](unsigned char c) { return std::isspace(c); });
  return s;
}

// How far from the box's most common colour its pixels are, in all and on average where.
struct Ink {
  double amount = 0, x = 0, y = 0;
};
Ink ink_in(const overlays::PngImage& image, const overlays::Rect& box, double px_per_pt) {
  const int x0 = std::max(0, static_cast<int>(box.x * px_per_pt) - 2);
  const int y0 = std::max(0, static_cast<int>(box.y * px_per_pt) - 2);
  const int x1 = std::min(image.width, static_cast<int>((box.x + box.width) * px_per_pt) + 3);
  const int y1 = std::min(image.height, static_cast<int>((box.y + box.height) * px_per_pt) + 3);
  std::map<std::tuple<int, int, int>, int> colours;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) ++colours[{image.at(x, y).r, image.at(x, y).g, image.at(x, y).b}];
  const auto [r, g, b] = std::max_element(colours.begin(), colours.end(), [](auto& p, auto& q) {
                           return p.second < q.second;
                         })->first;
  Ink ink;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const overlays::Rgb p = image.at(x, y);
      const double d = std::abs(p.r - r) + std::abs(p.g - g) + std::abs(p.b - b);
      ink.amount += d, ink.x += d * x, ink.y += d * y;
    }
  if (ink.amount > 0) ink.x /= ink.amount, ink.y /= ink.amount;
  return ink;
}

TEST_F(FigureLayout, EveryKindWritesItsTextAsSvgTextAndPdfTextWhereThePngPutsIt) {
  const bool tools = testing::run_command("command -v rsvg-convert pdftotext").exit_code == 0;
  if (!tools) GTEST_SKIP() << "no rsvg-convert or pdftotext";
  constexpr double kDpi = 150;
  for (const FigureKind& kind : figure_kinds()) {
    FigureStyle style;
    style.dpi = kDpi;
    overlays::LayoutRecorder recorder;
    for (const std::string ext : {".png", ".svg", ".pdf"})
      kind.draw(*saved_, style, *dir_ / (kind.name + ext));
    ASSERT_EQ(recorder.pages().size(), 3u) << kind.name;
    std::vector<std::string> drawn;
    for (const overlays::LayoutBox& box : recorder.pages()[1].boxes)
      if (box.kind == overlays::BoxKind::kText) drawn.push_back(box.label);
    EXPECT_FALSE(drawn.empty()) << kind.name;

    const auto svg = testing::run_python(kSvgTexts, quoted(*dir_ / (kind.name + ".svg")));
    ASSERT_EQ(svg.exit_code, 0) << svg.err;
    EXPECT_EQ(nlohmann::json::parse(svg.out).get<std::vector<std::string>>(), drawn) << kind.name;
    EXPECT_EQ(testing::read_text(*dir_ / (kind.name + ".svg")).find("<symbol"), std::string::npos)
        << kind.name << ": glyph outlines";

    const auto pdf = testing::run_command("pdftotext -raw -enc UTF-8 " +
                                          quoted(*dir_ / (kind.name + ".pdf")) + " -");
    ASSERT_EQ(pdf.exit_code, 0) << pdf.err;
    const std::string extracted = without_spaces(pdf.out);
    for (const std::string& text : drawn)
      EXPECT_NE(extracted.find(without_spaces(text)), std::string::npos)
          << kind.name << ": \"" << text << "\" not in the PDF's text";

    const auto back =
        testing::render_back(*dir_ / (kind.name + ".svg"), *dir_ / (kind.name + "-svg.png"), kDpi);
    ASSERT_EQ(back.exit_code, 0) << back.err;
    const auto png = overlays::read_png_image(*dir_ / (kind.name + ".png"));
    const auto svg_png = overlays::read_png_image(*dir_ / (kind.name + "-svg.png"));
    const double px_per_pt = kDpi / overlays::kPointsPerInch;
    for (const overlays::LayoutBox& box : recorder.pages()[0].boxes) {
      // Ink is measured against a plain background: a text drawn within a panel (an id over the
      // glyphs) shares its box with imagery that the two renderers antialias apart.
      if (box.kind != overlays::BoxKind::kText || box.within) continue;
      const Ink a = ink_in(png, box.rect, px_per_pt), b = ink_in(svg_png, box.rect, px_per_pt);
      EXPECT_NEAR(b.amount / a.amount, 1, 0.3) << kind.name << ": " << box.label;
      EXPECT_NEAR(b.x, a.x, 1.5) << kind.name << ": " << box.label;
      EXPECT_NEAR(b.y, a.y, 1.5) << kind.name << ": " << box.label;
    }
  }
}

}  // namespace
}  // namespace graspscope::exporting
