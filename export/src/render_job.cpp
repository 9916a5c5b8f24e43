#include "graspscope/export/render_job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/export/scene_json.hpp"
#include "graspscope/render/camera_json.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;

nlohmann::json RenderSummary::to_json() const {
  return {{"renderer", renderer},
          {"frames", frames},
          {"seconds", seconds},
          {"warnings", warnings},
          {"stable_poses_reused", stable_poses_reused}};
}

namespace {

std::string view_folder(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "views/%05d/", index);
  return name;
}

// What was drawn for a frame: its camera, its viewsphere coordinates, its noise.
nlohmann::json frame_record(const sessions::RenderedView& v, const std::string& folder) {
  nlohmann::json record;
  if (v.view)
    record["view"] = {{"radius_m", v.view->radius},
                      {"elevation_rad", v.view->elevation},
                      {"azimuth_rad", v.view->azimuth},
                      {"roll_rad", v.view->roll},
                      {"offset_m", {v.view->x, v.view->y}}};
  if (v.noise)
    record["noise"] = {{"gamma_factor", v.noise->gamma_factor},
                       {"gp_applied", v.noise->gp_applied}};
  record["folder"] = folder.empty() ? "." : folder;
  record["pose_camera_to_world"] = render::transform_json(v.scene.camera_pose);
  return record;
}

}  // namespace

RenderSummary run_render_job(const sessions::BuiltScene& built, const RenderJob& job,
                             const fs::path& out, Manifest& manifest) {
  const auto start = std::chrono::steady_clock::now();
  const sessions::RenderSpec& spec = job.spec;
  spec.validate();
  job.files.validate(render::scene_reach(built.scene, spec.request.table,
                                         spec.views > 0 ? &spec.view_ranges : nullptr));
  RenderSummary summary;
  for (const auto& o : built.objects) {
    summary.warnings.insert(summary.warnings.end(), o.warnings.begin(), o.warnings.end());
    if (o.stable_poses_known) summary.stable_poses_reused.push_back(o.name);
  }
  sessions::RenderSpec request = spec;
  const RenderFormats& formats = job.files.formats;
  request.request.depth = formats.depth_npy || formats.depth_png || formats.cloud ||
                          formats.cloud_ply || formats.occupancy;
  request.request.color = formats.color;
  request.request.mask = formats.mask;
  nlohmann::json frame_records = nlohmann::json::array();
  manifest.begin(out);
  summary.renderer =
      sessions::render_views(built, request, [&](const sessions::RenderedView& view) {
        const std::string prefix = spec.views > 0 ? view_folder(view.index) : "";
        write_frame_files(view.frame, view.scene, out, prefix, job.files, manifest);
        frame_records.push_back(frame_record(view, prefix));
      });
  if (spec.views > 0 || spec.noise) {
    write_json_file(out / "frames.json", frame_records);
    manifest.add("frames.json", "per frame: camera pose, viewsphere coordinates, noise drawn");
  }
  if (formats.scene) {
    write_json_file(out / "scene.json", scene_json(built));
    manifest.add("scene.json", "scene: objects, mass properties, stable poses");
  }
  summary.frames = std::max(spec.views, 1);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_json_file(out / "timings.json", {{"seconds", summary.seconds}, {"frames", summary.frames}});
  manifest.add("timings.json", "run time (the one file that differs between identical runs)");
  manifest.write(out);
  return summary;
}

}  // namespace graspscope::exporting
