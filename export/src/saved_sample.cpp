#include "graspscope/export/saved_sample.hpp"

#include <string>

#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/render/depth_image_file.hpp"
#include "sampler_edges_file.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;

bool is_grasps_file(const fs::path& path) {
  return has_schema(read_json_file(path), "graspscope.grasps/1");
}

SavedSample read_saved_sample(const fs::path& path) {
  SavedSample s;
  s.folder = path.parent_path();
  s.grasps = sessions::read_grasps_file(path);
  const nlohmann::json& d = s.grasps.diagnostics;
  if (!d.is_object() || d.value("sampler", std::string()) == "uniform")
    throw_file_error(path, "made by the uniform sampler, which has no stages to draw");
  if (!fs::exists(s.folder / kSamplerEdgesFile))
    throw_file_error(path,
                     "no sampler_edges.npy beside it (`sample` writes it with the "
                     "antipodal sampler)");
  s.depth = render::read_depth_image(s.folder / "depth.npy", s.grasps.intrinsics,
                                     "the grasps file's camera");
  s.sample.grasps = s.grasps.grasps;
  s.sample.edges = read_sampler_edges_file(s.folder / kSamplerEdgesFile);
  s.sample.diagnostics.edge_pixels = d.value("edge_pixels", s.sample.edges.size());
  return s;
}

}  // namespace graspscope::exporting
