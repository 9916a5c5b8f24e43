// The page layout a canvas records: text boxes measured from the font as drawn (aligned, rotated,
// under the canvas's transformation, the same in PNG and SVG), marked boxes, the recorder's
// nesting, and each rule of layout_problems() on boxes made to break it.
#include "graspscope/overlays/page_layout.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <string>

#include "graspscope/overlays/canvas.hpp"
#include "test_support.hpp"

namespace graspscope::overlays {
namespace {

using testing::ScratchDir;

PageLayout drawn(const std::filesystem::path& file, double angle_deg) {
  LayoutRecorder recorder;
  Canvas canvas(file, 4, 3, 100);
  canvas.draw_text(
      50, 60, "Grasp 12",
      {.size_pt = 10, .h_align = HAlign::kCenter, .v_align = VAlign::kTop, .angle_deg = angle_deg});
  cairo_translate(canvas.cr(), 100, 20);
  canvas.mark(BoxKind::kPanel, {0, 0, 80, 40}, "panel A");
  canvas.save();
  EXPECT_EQ(recorder.pages().size(), 1u);
  return recorder.pages().front();
}

TEST(PageLayout, TextBoxesAreTheFontsExtentsAtTheAnchor) {
  ScratchDir dir;
  const TextSize size = measure_text("Grasp 12", {.size_pt = 10});
  const PageLayout page = drawn(dir.path() / "a.png", 0);
  EXPECT_DOUBLE_EQ(page.width_pt, 288);
  EXPECT_DOUBLE_EQ(page.height_pt, 216);
  ASSERT_EQ(page.boxes.size(), 2u);
  const LayoutBox& text = page.boxes[0];
  EXPECT_EQ(text.kind, BoxKind::kText);
  EXPECT_EQ(text.label, "Grasp 12");
  EXPECT_DOUBLE_EQ(text.size_pt, 10);
  EXPECT_NEAR(text.rect.x, 50 - size.width / 2, 1e-9);
  EXPECT_NEAR(text.rect.y, 60, 1e-9);  // top-aligned: the ascent starts at the anchor
  EXPECT_NEAR(text.rect.width, size.width, 1e-9);
  EXPECT_NEAR(text.rect.height, size.height(), 1e-9);
  const LayoutBox& panel = page.boxes[1];  // marked after a translation
  EXPECT_EQ(panel.kind, BoxKind::kPanel);
  EXPECT_NEAR(panel.rect.x, 100, 1e-9);
  EXPECT_NEAR(panel.rect.y, 20, 1e-9);
  EXPECT_NEAR(panel.rect.width, 80, 1e-9);
  EXPECT_NEAR(panel.rect.height, 40, 1e-9);
}

TEST(PageLayout, RotatedTextHasItsSidesSwappedAndEveryFormatAgrees) {
  ScratchDir dir;
  const TextSize size = measure_text("Grasp 12", {.size_pt = 10});
  const PageLayout png = drawn(dir.path() / "a.png", 90);
  const PageLayout svg = drawn(dir.path() / "a.svg", 90);
  const Rect& r = png.boxes[0].rect;
  // Counter-clockwise by 90 degrees about (50, 60): the text runs upwards from the anchor, centred
  // on it, and its ascent extends to the right.
  EXPECT_NEAR(r.width, size.height(), 1e-9);
  EXPECT_NEAR(r.height, size.width, 1e-9);
  EXPECT_NEAR(r.x, 50, 1e-9);
  EXPECT_NEAR(r.y, 60 - size.width / 2, 1e-9);
  for (std::size_t i = 0; i < png.boxes.size(); ++i) {
    EXPECT_NEAR(svg.boxes[i].rect.x, png.boxes[i].rect.x, 1e-9);
    EXPECT_NEAR(svg.boxes[i].rect.y, png.boxes[i].rect.y, 1e-9);
    EXPECT_NEAR(svg.boxes[i].rect.width, png.boxes[i].rect.width, 1e-9);
    EXPECT_NEAR(svg.boxes[i].rect.height, png.boxes[i].rect.height, 1e-9);
  }
}

TEST(PageLayout, TheInnermostRecorderCollectsAndNoneOutsideOne) {
  ScratchDir dir;
  { Canvas(dir.path() / "none.png", 1, 1, 50).save(); }  // no recorder: nothing to collect
  EXPECT_EQ(LayoutRecorder::active(), nullptr);
  LayoutRecorder outer;
  {
    LayoutRecorder inner;
    Canvas(dir.path() / "inner.png", 1, 1, 50).save();
    EXPECT_EQ(inner.pages().size(), 1u);
  }
  EXPECT_EQ(LayoutRecorder::active(), &outer);
  Canvas(dir.path() / "outer.png", 1, 1, 50).save();
  ASSERT_EQ(outer.pages().size(), 1u);
  EXPECT_EQ(outer.pages()[0].file.filename(), "outer.png");
}

LayoutBox text(Rect r, bool within = false, double size_pt = 8) {
  return {.kind = BoxKind::kText, .rect = r, .label = "t", .size_pt = size_pt, .within = within};
}
LayoutBox box(BoxKind kind, Rect r) { return {.kind = kind, .rect = r, .label = "b"}; }

std::size_t problems(std::vector<LayoutBox> boxes, double min_text_pt = 0) {
  return layout_problems({"f.png", 100, 100, std::move(boxes)}, min_text_pt).size();
}

TEST(PageLayout, ProblemsAreOverlapsEdgesAndSmallText) {
  const Rect panel{10, 10, 50, 50};
  EXPECT_EQ(problems({text({0, 0, 10, 5}), text({10, 0, 10, 5})}), 0u);  // touching pieces
  EXPECT_EQ(problems({text({0, 0, 10, 5}), text({9, 0, 10, 5})}), 1u);   // 1 pt over
  EXPECT_EQ(problems({text({95, 0, 10, 5})}), 1u);                       // off the right edge
  EXPECT_EQ(problems({text({0, -1, 10, 5})}), 1u);                       // off the top
  EXPECT_EQ(problems({box(BoxKind::kPanel, panel), text({20, 20, 10, 5})}), 1u);
  EXPECT_EQ(problems({box(BoxKind::kPanel, panel), text({20, 20, 10, 5}, true)}), 0u);
  EXPECT_EQ(problems({box(BoxKind::kPanel, panel), text({55, 20, 10, 5}, true)}), 1u);  // across
  EXPECT_EQ(problems({box(BoxKind::kPanel, panel), box(BoxKind::kLegend, {20, 20, 10, 10})}), 0u);
  EXPECT_EQ(problems({box(BoxKind::kPanel, panel), box(BoxKind::kColorbar, {55, 20, 10, 10})}), 1u);
  EXPECT_EQ(problems({text({0, 0, 10, 5}, false, 6.5)}, 7), 1u);
  EXPECT_EQ(problems({text({0, 0, 10, 5}, false, 7)}, 7), 0u);
  EXPECT_EQ(problems({text({0, 0, 0, 0}), text({0, 0, 0, 0})}), 0u);  // nothing drawn
}

}  // namespace
}  // namespace graspscope::overlays
