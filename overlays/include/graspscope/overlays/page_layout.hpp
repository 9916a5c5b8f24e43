// What a figure put where on its page, as the canvas saw it drawn: every text's box, measured from
// the font as drawn (rotation and the canvas's transformation included), and the panels, colour
// bars and legends the figure marks. layout_problems() says what overlaps or leaves the page.
// A LayoutRecorder collects the pages of every canvas saved on its thread while it lives, so a
// figure is checked through the very writer that makes it.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "graspscope/overlays/export.hpp"

namespace graspscope::overlays {

struct Rect {  // points on the canvas, y down
  double x = 0, y = 0, width = 0, height = 0;
};

enum class BoxKind { kText, kPanel, kColorbar, kLegend };
GRASPSCOPE_OVERLAYS_API const char* box_kind_name(BoxKind kind);  // "text", "panel", ...

struct LayoutBox {
  BoxKind kind = BoxKind::kText;
  Rect rect;           // page points, y down: the axis-aligned box around what was drawn
  std::string label;   // the text, or the name the figure gave the box
  double size_pt = 0;  // text: its font size
  // text: drawn on purpose within a panel or a legend (an id beside a grasp, a caption in a
  // cell): it may lie inside one such box, never across its edge.
  bool within = false;
};

struct PageLayout {
  std::filesystem::path file;
  double width_pt = 0, height_pt = 0;
  std::vector<LayoutBox> boxes;  // in the order drawn
};

// Everything wrong with a page, a line each, naming the boxes (empty: nothing wrong):
// - a box with an area that is not inside the page (0.5 pt of slack);
// - two texts that meet (by more than 0.25 pt each way: pieces of one line touch);
// - a text that meets a panel, colour bar or legend without being `within` one and inside it;
// - two panels, colour bars or legends that meet without one lying inside the other;
// - a text smaller than min_text_pt (0: no minimum).
GRASPSCOPE_OVERLAYS_API std::vector<std::string> layout_problems(const PageLayout& page,
                                                                 double min_text_pt = 0);

// While one lives, every Canvas saved on this thread adds its page here (recorders nest: the
// innermost collects). Not copyable; pages() in the order saved.
class GRASPSCOPE_OVERLAYS_API LayoutRecorder {
 public:
  LayoutRecorder();
  ~LayoutRecorder();
  LayoutRecorder(const LayoutRecorder&) = delete;
  LayoutRecorder& operator=(const LayoutRecorder&) = delete;
  const std::vector<PageLayout>& pages() const { return pages_; }

  // The recorder collecting on this thread, or null; for Canvas.
  static LayoutRecorder* active();
  void add(PageLayout page) { pages_.push_back(std::move(page)); }

 private:
  std::vector<PageLayout> pages_;
  LayoutRecorder* outer_ = nullptr;
};

}  // namespace graspscope::overlays
