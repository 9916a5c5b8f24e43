#include "graspscope/export/render_job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/core/progress.hpp"
#include "graspscope/render/renderer.hpp"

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
         {"stable_poses", poses},
         {"pose_object_to_world", matrix_json(built.scene.objects[i].pose.matrix())},
         {"warnings", o.warnings}});
  }
  const nlohmann::json camera = {
      {"intrinsics", render::intrinsics_json(built.scene.intrinsics)},
      {"pose_camera_to_world", matrix_json(built.scene.camera_pose.isometry().matrix())}};
  return {{"objects", objects}, {"table", built.scene.table.enabled}, {"camera", camera}};
}

std::string view_folder(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "views/%05d/", index);
  return name;
}

}  // namespace

RenderSummary run_render_job(const sessions::BuiltScene& built, const RenderJob& job,
                             const fs::path& out, Manifest& manifest) {
  const auto start = std::chrono::steady_clock::now();
  job.view_ranges.validate("views");
  if (job.noise) job.noise->validate("noise");
  job.files.validate(
      scene_reach(built.scene, job.table, job.views > 0 ? &job.view_ranges : nullptr));
  RenderSummary summary;
  for (const auto& o : built.objects) {
    summary.warnings.insert(summary.warnings.end(), o.warnings.begin(), o.warnings.end());
  }
  auto renderer = render::make_renderer();
  summary.renderer = renderer->description();
  render::RenderRequest request;
  const RenderFormats& formats = job.files.formats;
  request.depth = formats.depth_npy || formats.depth_png || formats.cloud || formats.cloud_ply ||
                  formats.occupancy;
  request.color = formats.color;
  request.mask = formats.mask;
  request.table = job.table;

  // Views look at the first object's centre of mass (plus the sampled offset).
  const Eigen::Vector2d object_xy =
      built.objects.empty()
          ? Eigen::Vector2d::Zero()
          : Eigen::Vector2d(
                (built.scene.objects[0].pose * built.objects[0].mass.center_of_mass).head<2>());

  const RandomStream root(job.seed);
  render::Scene scene = built.scene;
  const int frames = std::max(job.views, 1);
  Progress progress("render views", static_cast<std::size_t>(frames),
                    job.progress && job.views > 0 && Progress::stderr_is_terminal());
  // What was drawn for each frame: its camera, its viewsphere coordinates, its noise.
  nlohmann::json frame_records = nlohmann::json::array();
  for (int i = 0; i < frames; ++i) {
    RandomStream random = root.substream(static_cast<std::uint64_t>(i));
    std::string prefix;
    nlohmann::json record;
    if (job.views > 0) {
      const render::ViewSample view = render::sample_view(job.view_ranges, object_xy, random);
      scene.camera_pose = view.camera_pose;
      scene.camera_pose.from_frame = scene.intrinsics.frame;
      prefix = view_folder(i);
      record["view"] = {{"radius_m", view.radius},
                        {"elevation_rad", view.elevation},
                        {"azimuth_rad", view.azimuth},
                        {"roll_rad", view.roll},
                        {"offset_m", {view.x, view.y}}};
    }
    render::Frame frame = renderer->render(scene, request);
    if (job.noise && !frame.depth.empty()) {
      const render::DepthNoiseApplied noise =
          render::apply_depth_noise(frame.depth, *job.noise, random);
      record["noise"] = {{"gamma_factor", noise.gamma_factor}, {"gp_applied", noise.gp_applied}};
    }
    write_frame_files(frame, scene, out, prefix, job.files, manifest);
    record["folder"] = prefix.empty() ? "." : prefix;
    record["pose_camera_to_world"] = matrix_json(scene.camera_pose.isometry().matrix());
    frame_records.push_back(record);
    progress.advance();
  }
  if (job.views > 0 || job.noise) {
    write_json_file(out / "frames.json", frame_records);
    manifest.add("frames.json", "per frame: camera pose, viewsphere coordinates, noise drawn");
  }
  if (formats.scene) {
    write_json_file(out / "scene.json", scene_json(built));
    manifest.add("scene.json", "scene: objects, mass properties, stable poses");
  }
  summary.frames = frames;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_json_file(out / "timings.json", {{"seconds", summary.seconds}, {"frames", frames}});
  manifest.add("timings.json", "run time (the one file that differs between identical runs)");
  manifest.write(out);
  return summary;
}

}  // namespace graspscope::exporting
