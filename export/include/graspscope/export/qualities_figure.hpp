// The grasps of a `score` output folder on its depth image coloured by E (its qualities.png),
// redrawn from qualities.json and the grasps.json and depth.npy that score writes beside it.
#pragma once

#include <filesystem>

#include "graspscope/export/export.hpp"
#include "graspscope/export/figure_style.hpp"

namespace graspscope::exporting {

// Whether path is a qualities.json (its schema graspscope.qualities/...); false for any other
// JSON, Error naming it where it is not JSON.
GRASPSCOPE_EXPORT_API bool is_qualities_file(const std::filesystem::path& path);

// Draws qualities.png's figure in style (its size, font, colour map and range, glyphs, ids and
// class labels) to out (PNG, SVG or PDF). Error naming the file missing (a folder of a `score`
// run without a depth image has no figure to redraw) or a grasp id of qualities.json that
// grasps.json does not hold.
GRASPSCOPE_EXPORT_API void write_qualities_figure(const std::filesystem::path& qualities_json,
                                                  const FigureStyle& style,
                                                  const std::filesystem::path& out);

}  // namespace graspscope::exporting
