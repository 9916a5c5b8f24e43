#include "graspscope/export/frame_files.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "graspscope/core/error.hpp"
#include "graspscope/core/npy.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "graspscope/overlays/depth_figure.hpp"
#include "graspscope/overlays/png_file.hpp"
#include "graspscope/render/occupancy_map.hpp"
#include "graspscope/render/point_cloud.hpp"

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

void FrameFileOptions::validate(double reach) const {
  if (formats.occupancy) render::check_octree_resolution(octree_resolution, reach);
}

namespace {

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

}  // namespace

void write_frame_files(const render::Frame& frame, const render::Scene& scene, const fs::path& out,
                       const std::string& prefix, const FrameFileOptions& options,
                       Manifest& manifest) {
  const RenderFormats& f = options.formats;
  if (f.depth_npy) {
    write_image_npy(frame.depth, NpyType::kFloat32, out / prefix / "depth.npy");
    manifest.add(prefix + "depth.npy", "depth (float32 H x W, metres, 0 = no return)");
  }
  if (f.depth_png) {
    overlays::write_depth_figure(frame.depth, out / prefix / "depth.png");
    manifest.add(prefix + "depth.png", "depth figure (gray_r, colour bar in metres)");
  }
  if (f.color) {
    overlays::write_png(frame.color, out / prefix / "color.png");
    manifest.add(prefix + "color.png", "shaded colour image");
  }
  if (f.mask) {
    write_image_npy(frame.mask, NpyType::kUint16, out / prefix / "mask.npy");
    manifest.add(prefix + "mask.npy",
                 "segmentation (uint16 H x W object ids, 0 = table/background)");
    overlays::write_png(colorize_mask(frame.mask), out / prefix / "mask.png");
    manifest.add(prefix + "mask.png", "segmentation figure");
  }
  if (f.camera) {
    render::write_intrinsics(scene.intrinsics, out / prefix / "camera.intr");
    manifest.add(prefix + "camera.intr", "camera intrinsics (autolab_core .intr)");
    render::write_transform(scene.camera_pose, out / prefix / "camera.tf");
    manifest.add(prefix + "camera.tf", "camera pose T_camera_world (autolab_core .tf)");
  }
  if (f.cloud || f.cloud_ply || f.occupancy) {
    const auto camera_points = render::deproject_depth(frame.depth, scene.intrinsics);
    const auto world_points = render::transform_points(camera_points, scene.camera_pose);
    const bool world = options.cloud_frame == CloudFrame::kWorld;
    const auto& cloud = world ? world_points : camera_points;
    const char* kind =
        world ? "point cloud (world frame, metres)" : "point cloud (camera frame, metres)";
    if (f.cloud) {
      render::write_pcd(cloud, out / prefix / "cloud.pcd");
      manifest.add(prefix + "cloud.pcd", kind);
    }
    if (f.cloud_ply) {
      render::write_ply(cloud, out / prefix / "cloud.ply");
      manifest.add(prefix + "cloud.ply", kind);
    }
    if (f.occupancy) {
      const render::OccupancyMap map(world_points, scene.camera_pose.translation.cast<float>(),
                                     options.octree_resolution);
      map.write_bt(out / prefix / "occupancy.bt");
      manifest.add(prefix + "occupancy.bt", "occupancy OcTree (OctoMap .bt, world frame)");
    }
  }
}

}  // namespace graspscope::exporting
