#include "graspscope/export/render_job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/core/npy.hpp"
#include "graspscope/core/progress.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "graspscope/overlays/depth_figure.hpp"
#include "graspscope/overlays/png_file.hpp"
#include "graspscope/render/occupancy_map.hpp"
#include "graspscope/render/point_cloud.hpp"
#include "graspscope/render/renderer.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;

RenderFormats RenderFormats::parse(const std::string& list) {
  if (list == "default") return RenderFormats{};
  RenderFormats f{};
  if (list == "all") {
    f.cloud_ply = true;
    return f;
  }
  f = RenderFormats::none();
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    bool* flag = name == "npy"         ? &f.depth_npy
                 : name == "png"       ? &f.depth_png
                 : name == "color"     ? &f.color
                 : name == "mask"      ? &f.mask
                 : name == "camera"    ? &f.camera
                 : name == "cloud"     ? &f.cloud
                 : name == "ply"       ? &f.cloud_ply
                 : name == "occupancy" ? &f.occupancy
                 : name == "scene"     ? &f.scene
                                       : nullptr;
    if (flag == nullptr) throw Error("--formats: unknown format '" + name + "' (" + help() + ")");
    *flag = true;
  }
  return f;
}

RenderFormats RenderFormats::none() {
  RenderFormats f;
  for (bool* flag : {&f.depth_npy, &f.depth_png, &f.color, &f.mask, &f.camera, &f.cloud,
                     &f.occupancy, &f.scene, &f.cloud_ply})
    *flag = false;
  return f;
}

const char* RenderFormats::help() {
  return "default (all but ply), all, or a comma-separated list of npy (depth.npy), png "
         "(depth.png), color (color.png), mask (mask.npy, mask.png), camera (camera.intr, "
         "camera.tf), cloud (cloud.pcd), ply (cloud.ply), occupancy (occupancy.bt), scene "
         "(scene.json)";
}

nlohmann::json RenderSummary::to_json() const {
  return {{"renderer", renderer}, {"frames", frames}, {"seconds", seconds}, {"warnings", warnings}};
}

namespace {

nlohmann::json matrix_json(const Eigen::Matrix4d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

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

cv::Mat colorize_mask(const cv::Mat& mask) {
  cv::Mat bgr(mask.size(), CV_8UC3);
  for (int r = 0; r < mask.rows; ++r) {
    for (int c = 0; c < mask.cols; ++c) {
      const overlays::Rgb color = overlays::id_color(mask.at<std::uint16_t>(r, c));
      bgr.at<cv::Vec3b>(r, c) = {color.b, color.g, color.r};
    }
  }
  return bgr;
}

void write_image_npy(const cv::Mat& image, NpyType type, const fs::path& path) {
  GS_CHECK(image.isContinuous(), "image must be continuous");
  write_npy(path, type,
            {static_cast<std::size_t>(image.rows), static_cast<std::size_t>(image.cols)},
            image.data);
}

class ViewWriter {
 public:
  ViewWriter(const RenderJob& job, const fs::path& out, Manifest& manifest)
      : job_(job), out_(out), manifest_(manifest) {}

  void write(const render::Frame& frame, const render::Scene& scene, const std::string& prefix) {
    const RenderFormats& f = job_.formats;
    if (f.depth_npy) {
      write_image_npy(frame.depth, NpyType::kFloat32, out_ / prefix / "depth.npy");
      manifest_.add(prefix + "depth.npy", "depth (float32 H x W, metres, 0 = no return)");
    }
    if (f.depth_png) {
      overlays::write_depth_figure(frame.depth, out_ / prefix / "depth.png");
      manifest_.add(prefix + "depth.png", "depth figure (gray_r, colour bar in metres)");
    }
    if (f.color) {
      overlays::write_png(frame.color, out_ / prefix / "color.png");
      manifest_.add(prefix + "color.png", "shaded colour image");
    }
    if (f.mask) {
      write_image_npy(frame.mask, NpyType::kUint16, out_ / prefix / "mask.npy");
      manifest_.add(prefix + "mask.npy",
                    "segmentation (uint16 H x W object ids, 0 = table/background)");
      overlays::write_png(colorize_mask(frame.mask), out_ / prefix / "mask.png");
      manifest_.add(prefix + "mask.png", "segmentation figure");
    }
    if (f.camera) {
      render::write_intrinsics(scene.intrinsics, out_ / prefix / "camera.intr");
      manifest_.add(prefix + "camera.intr", "camera intrinsics (autolab_core .intr)");
      render::write_transform(scene.camera_pose, out_ / prefix / "camera.tf");
      manifest_.add(prefix + "camera.tf", "camera pose T_camera_world (autolab_core .tf)");
    }
    if (f.cloud || f.cloud_ply || f.occupancy) {
      const auto camera_points = render::deproject_depth(frame.depth, scene.intrinsics);
      const auto world_points = render::transform_points(camera_points, scene.camera_pose);
      const bool world = job_.cloud_frame == CloudFrame::kWorld;
      const auto& cloud = world ? world_points : camera_points;
      const char* kind =
          world ? "point cloud (world frame, metres)" : "point cloud (camera frame, metres)";
      if (f.cloud) {
        render::write_pcd(cloud, out_ / prefix / "cloud.pcd");
        manifest_.add(prefix + "cloud.pcd", kind);
      }
      if (f.cloud_ply) {
        render::write_ply(cloud, out_ / prefix / "cloud.ply");
        manifest_.add(prefix + "cloud.ply", kind);
      }
      if (f.occupancy) {
        const render::OccupancyMap map(world_points, scene.camera_pose.translation.cast<float>(),
                                       job_.octree_resolution);
        map.write_bt(out_ / prefix / "occupancy.bt");
        manifest_.add(prefix + "occupancy.bt", "occupancy OcTree (OctoMap .bt, world frame)");
      }
    }
  }

 private:
  const RenderJob& job_;
  fs::path out_;
  Manifest& manifest_;
};

// How far from the world origin anything in the output can lie: the table, the objects and the
// camera (its own pose, or the farthest a viewsphere view about an object can be).
double scene_reach(const sessions::BuiltScene& built, const RenderJob& job) {
  double objects = 0.0;
  for (const auto& object : built.scene.objects) {
    const auto box = render::bounding_box(render::transformed(*object.mesh, object.pose));
    objects = std::max({objects, box.min().cwiseAbs().maxCoeff(), box.max().cwiseAbs().maxCoeff()});
  }
  const auto& v = job.view_ranges;
  const double camera = job.views > 0
                            ? objects + v.max_radius +
                                  std::hypot(std::max(std::abs(v.min_x), std::abs(v.max_x)),
                                             std::max(std::abs(v.min_y), std::abs(v.max_y)))
                            : built.scene.camera_pose.translation.cwiseAbs().maxCoeff();
  const double table = built.scene.table.enabled && job.table ? built.scene.table.half_size : 0.0;
  return std::max({objects, camera, table});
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
  if (job.formats.occupancy) {
    // OctoMap's 16-bit keys reach 32767 leaves from the origin; check before writing anything.
    const double reach = scene_reach(built, job);
    if (!(job.octree_resolution > 0) || reach >= 32767.0 * job.octree_resolution)
      throw Error("--octree-resolution " + std::to_string(job.octree_resolution) +
                  " m is too fine for a scene reaching " + std::to_string(reach) +
                  " m from the origin (OctoMap spans 32767 leaves each way; use at least " +
                  std::to_string(reach / 32767.0) + " m)");
  }
  RenderSummary summary;
  for (const auto& o : built.objects) {
    summary.warnings.insert(summary.warnings.end(), o.warnings.begin(), o.warnings.end());
  }
  auto renderer = render::make_renderer();
  summary.renderer = renderer->description();
  render::RenderRequest request;
  request.depth = job.formats.depth_npy || job.formats.depth_png || job.formats.cloud ||
                  job.formats.cloud_ply || job.formats.occupancy;
  request.color = job.formats.color;
  request.mask = job.formats.mask;
  request.table = job.table;

  // Views look at the first object's centre of mass (plus the sampled offset).
  const Eigen::Vector2d object_xy =
      built.objects.empty()
          ? Eigen::Vector2d::Zero()
          : Eigen::Vector2d(
                (built.scene.objects[0].pose * built.objects[0].mass.center_of_mass).head<2>());

  ViewWriter writer(job, out, manifest);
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
    writer.write(frame, scene, prefix);
    record["folder"] = prefix.empty() ? "." : prefix;
    record["pose_camera_to_world"] = matrix_json(scene.camera_pose.isometry().matrix());
    frame_records.push_back(record);
    progress.advance();
  }
  if (job.views > 0 || job.noise) {
    write_json_file(out / "frames.json", frame_records);
    manifest.add("frames.json", "per frame: camera pose, viewsphere coordinates, noise drawn");
  }
  if (job.formats.scene) {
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
