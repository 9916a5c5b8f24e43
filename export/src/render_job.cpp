#include "graspscope/export/render_job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/render/camera_json.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;

nlohmann::json RenderSummary::to_json() const {
  return {{"renderer", renderer}, {"frames", frames}, {"seconds", seconds}, {"warnings", warnings}};
}

namespace {

nlohmann::json vector_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json scene_json(const sessions::BuiltScene& built) {
  nlohmann::json objects = nlohmann::json::array();
  for (std::size_t i = 0; i < built.objects.size(); ++i) {
    const auto& o = built.objects[i];
    nlohmann::json poses = nlohmann::json::array();
    for (const auto& p : o.stable_poses) {
      poses.push_back(
          {{"probability", p.probability}, {"face_normal", vector_json(p.face_normal)}});
    }
    // A solid's mass and inertia need a closed mesh; an open one has only a surface centroid.
    nlohmann::json inertia = nullptr, mass = nullptr;
    if (!o.mass.from_surface) {
      mass = o.mass.mass;
      inertia = nlohmann::json::array();
      for (int r = 0; r < 3; ++r)
        inertia.push_back({o.mass.inertia(r, 0), o.mass.inertia(r, 1), o.mass.inertia(r, 2)});
    }
    objects.push_back(
        {{"name", o.name},
         {"id", built.scene.objects[i].id},
         {"mesh", o.mesh.string()},
         {"vertices", o.vertex_count},
         {"triangles", o.triangle_count},
         {"closed", o.mass.closed},
         {"from_surface", o.mass.from_surface},
         {"volume_m3", o.mass.volume},
         {"mass_kg", mass},
         {"density_kg_m3", sessions::kObjectDensity},
         {"center_of_mass_m", vector_json(o.mass.center_of_mass)},
         {"inertia_kg_m2", inertia},
         {"bounding_box_m",
          {vector_json(o.mass.bounding_box.min()), vector_json(o.mass.bounding_box.max())}},
         {"stable_pose", o.stable_pose},
         {"as_modelled", o.as_modelled},
         {"stable_poses", poses},
         {"pose_object_to_world", render::transform_json(built.scene.objects[i].pose)},
         {"warnings", o.warnings}});
  }
  return {{"objects", objects},
          {"table", built.scene.table.enabled},
          {"camera", render::camera_json(built.scene.intrinsics, built.scene.camera_pose)}};
}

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
  for (const auto& o : built.objects)
    summary.warnings.insert(summary.warnings.end(), o.warnings.begin(), o.warnings.end());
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
