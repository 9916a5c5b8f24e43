#include "graspscope/overlays/page_layout.hpp"

#include <algorithm>
#include <cstdio>

namespace graspscope::overlays {
namespace {

thread_local LayoutRecorder* active_recorder = nullptr;

constexpr double kPageSlack = 0.5;  // points
constexpr double kTouch = 0.25;     // points each way: pieces of one line of text touch

bool has_area(const Rect& r) { return r.width > 0 && r.height > 0; }

// a and b overlap by more than slack on both axes.
bool meet(const Rect& a, const Rect& b, double slack) {
  return a.x + slack < b.x + b.width && b.x + slack < a.x + a.width &&
         a.y + slack < b.y + b.height && b.y + slack < a.y + a.height;
}

bool inside(const Rect& inner, const Rect& outer, double slack) {
  return inner.x >= outer.x - slack && inner.y >= outer.y - slack &&
         inner.x + inner.width <= outer.x + outer.width + slack &&
         inner.y + inner.height <= outer.y + outer.height + slack;
}

std::string describe(const LayoutBox& box) {
  char where[96];
  std::snprintf(where, sizeof where, " at (%.1f, %.1f) %.1f x %.1f pt", box.rect.x, box.rect.y,
                box.rect.width, box.rect.height);
  return std::string(box_kind_name(box.kind)) + " \"" + box.label + "\"" + where;
}

}  // namespace

const char* box_kind_name(BoxKind kind) {
  switch (kind) {
    case BoxKind::kText:
      return "text";
    case BoxKind::kPanel:
      return "panel";
    case BoxKind::kColorbar:
      return "colour bar";
    case BoxKind::kLegend:
      break;
  }
  return "legend";
}

std::vector<std::string> layout_problems(const PageLayout& page, double min_text_pt) {
  std::vector<std::string> problems;
  const Rect sheet{0, 0, page.width_pt, page.height_pt};
  const auto& boxes = page.boxes;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const LayoutBox& a = boxes[i];
    if (!has_area(a.rect)) continue;
    if (!inside(a.rect, sheet, kPageSlack)) problems.push_back(describe(a) + " leaves the page");
    if (a.kind == BoxKind::kText && min_text_pt > 0 && a.size_pt < min_text_pt - 1e-9) {
      char size[64];
      std::snprintf(size, sizeof size, " is %.2f pt, under %.2f pt", a.size_pt, min_text_pt);
      problems.push_back(describe(a) + size);
    }
    for (std::size_t j = i + 1; j < boxes.size(); ++j) {
      const LayoutBox& b = boxes[j];
      if (!has_area(b.rect) || !meet(a.rect, b.rect, kTouch)) continue;
      const bool a_text = a.kind == BoxKind::kText, b_text = b.kind == BoxKind::kText;
      if (a_text && b_text) {
        problems.push_back(describe(a) + " meets " + describe(b));
      } else if (a_text != b_text) {
        const LayoutBox& text = a_text ? a : b;
        const LayoutBox& box = a_text ? b : a;
        if (!(text.within && inside(text.rect, box.rect, kTouch)))
          problems.push_back(describe(text) + " meets " + describe(box));
      } else if (!inside(a.rect, b.rect, kTouch) && !inside(b.rect, a.rect, kTouch)) {
        problems.push_back(describe(a) + " meets " + describe(b));
      }
    }
  }
  return problems;
}

LayoutRecorder::LayoutRecorder() : outer_(active_recorder) { active_recorder = this; }
LayoutRecorder::~LayoutRecorder() { active_recorder = outer_; }
LayoutRecorder* LayoutRecorder::active() { return active_recorder; }

}  // namespace graspscope::overlays
