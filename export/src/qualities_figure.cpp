#include "graspscope/export/qualities_figure.hpp"

#include <map>

#include "fit_to_style.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/export/qualities_file.hpp"
#include "graspscope/overlays/quality_figure.hpp"
#include "graspscope/render/depth_image_file.hpp"
#include "graspscope/sessions/grasp_json.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;

bool is_qualities_file(const fs::path& path) {
  return has_schema(read_json_file(path), "graspscope.qualities/1");
}

void write_qualities_figure(const fs::path& qualities_json, const FigureStyle& style,
                            const fs::path& out) {
  const QualitiesFile q = read_qualities_file(qualities_json);
  const fs::path dir = qualities_json.parent_path();
  for (const char* name : {"grasps.json", "depth.npy"})
    if (!fs::exists(dir / name))
      throw_file_error(dir / name,
                       "is missing: `score` writes it beside qualities.json where it had a depth "
                       "image to draw on (its qualities.png)");
  const sessions::GraspFile file = sessions::read_grasps_file(dir / "grasps.json");
  const cv::Mat depth =
      render::read_depth_image(dir / "depth.npy", file.intrinsics, "the grasp file's camera");
  std::map<std::int64_t, std::size_t> index;
  for (std::size_t i = 0; i < file.ids.size(); ++i) index[file.ids[i]] = i;
  std::vector<sessions::Grasp2D> grasps;
  std::vector<double> e;
  overlays::QualityFigureOptions o;
  for (std::size_t i = 0; i < q.ids.size(); ++i) {
    const auto at = index.find(q.ids[i]);
    if (at == index.end())
      throw_file_error(qualities_json, "grasp id " + std::to_string(q.ids[i]) +
                                           " is not one of grasps.json's beside it");
    grasps.push_back(file.grasps[at->second]);
    e.push_back(q.qualities[i].expected);
    if (style.class_labels) o.classes.push_back(q.qualities[i].most_likely);
    if (style.ids) o.ids.push_back(static_cast<std::uint64_t>(q.ids[i]));
  }
  o.colormap = style.colormap;
  o.dpi = style.dpi;
  o.glyph = style.glyph;
  o.font_pt = style.font_pt;
  o.range = style.range;
  fit_to_style(
      o.width_in,
      [&] { return overlays::quality_figure_layout(depth, grasps, file.intrinsics, o, e); }, style);
  overlays::write_quality_figure(depth, grasps, e, file.intrinsics, file.gripper, o, out);
}

}  // namespace graspscope::exporting
