// Every figure kind's page as drawn, at its own size and at a paper's column and text widths:
// each text box, panel, colour bar and legend the canvas recorded lies on the page and apart from
// the others (overlays::layout_problems), and at a paper's width no text is under 7 pt. The
// figures are drawn from the demo's saved session, through the writers `run` and `figure` use.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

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

// A `sample` folder's grasps.json, read back (FigureLayout's set-up makes it).
const SavedSample* sample_ = nullptr;

std::vector<FigureKind> figure_kinds() {
  std::vector<FigureKind> kinds;
  for (const SessionFigure f :
       {SessionFigure::kGrasps, SessionFigure::kSampling, SessionFigure::kCem,
        SessionFigure::kHeatmap, SessionFigure::kCrops, SessionFigure::kSection})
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
      const fs::path out = *dir_ / (kind.name + "-" + paper.name + ".png");
      overlays::LayoutRecorder recorder;
      kind.draw(*saved_, style, out);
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

}  // namespace
}  // namespace graspscope::exporting
