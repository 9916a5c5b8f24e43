#include "graspscope/overlays/crop_montage.hpp"

#include <cairo.h>

#include <algorithm>
#include <string>

#include "cairo_image.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/overlays/colormap.hpp"

namespace graspscope::overlays {

void write_crop_montage(const std::vector<cv::Mat>& crops, const std::vector<std::string>& captions,
                        const std::string& title, const std::filesystem::path& png, int columns,
                        int zoom) {
  GS_CHECK(crops.size() == captions.size(), "one caption per crop");
  GS_CHECK(columns > 0 && zoom > 0, "montage layout must be positive");
  const auto first =
      std::find_if(crops.begin(), crops.end(), [](const cv::Mat& c) { return !c.empty(); });
  const int size = first == crops.end() ? 32 : first->cols;
  const int cell = size * zoom, label = 18, gap = 8, heading = 28;
  const int cols = std::max(1, std::min<int>(columns, static_cast<int>(crops.size())));
  const int rows = std::max<int>(1, (static_cast<int>(crops.size()) + cols - 1) / cols);
  cairo_text_extents_t extents;
  {
    const Surface probe = make_surface(1, 1);
    const Context measure = make_context(probe.get());
    cairo_select_font_face(measure.get(), "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(measure.get(), 14);
    cairo_text_extents(measure.get(), title.c_str(), &extents);
  }
  const int width =
      std::max(gap + cols * (cell + gap), static_cast<int>(extents.x_advance) + 2 * gap);
  const Surface surface = make_surface(width, heading + rows * (cell + label + gap) + gap);
  const Context owner = make_context(surface.get());
  cairo_t* cr = owner.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 14);
  cairo_move_to(cr, gap, 19);
  cairo_show_text(cr, title.c_str());
  cairo_set_font_size(cr, 12);
  const Colormap map = Colormap::named("gray_r");
  for (std::size_t i = 0; i < crops.size(); ++i) {
    if (crops[i].empty()) continue;
    GS_CHECK(crops[i].type() == CV_32FC1 && crops[i].cols == size && crops[i].rows == size,
             "square float32 crops");
    const double x = gap + static_cast<double>(i % cols) * (cell + gap);
    const double y = heading + static_cast<double>(i / cols) * (cell + label + gap);
    const auto [lo, hi] = depth_range(crops[i]);
    const Surface crop = depth_surface(crops[i], lo, hi, map);
    cairo_save(cr);
    cairo_translate(cr, x, y);
    cairo_scale(cr, zoom, zoom);
    cairo_set_source_surface(cr, crop.get(), 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
    cairo_paint(cr);
    cairo_restore(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x, y + cell + 13);
    cairo_show_text(cr, captions[i].c_str());
  }
  cairo_surface_flush(surface.get());
  write_surface_png(surface.get(), png);
}

}  // namespace graspscope::overlays
