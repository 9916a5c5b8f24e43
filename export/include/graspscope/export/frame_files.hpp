// The files of one rendered frame in an output folder (depth.npy, depth.png, color.png, the mask,
// the camera, the cloud, the occupancy map), each listed in the folder's manifest.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "graspscope/core/manifest.hpp"
#include "graspscope/export/export.hpp"
#include "graspscope/render/renderer.hpp"
#include "graspscope/render/viewsphere.hpp"

// The export room's namespace is `exporting`: `export` is a C++ keyword.
namespace graspscope::exporting {

// Which files each view writes.
struct GRASPSCOPE_EXPORT_API RenderFormats {
  bool depth_npy = true;   // depth.npy, float32 H x W metres
  bool depth_png = true;   // depth.png, colour-mapped with a colour bar
  bool color = true;       // color.png
  bool mask = true;        // mask.npy (uint16 ids) and mask.png
  bool camera = true;      // camera.intr and camera.tf
  bool cloud = true;       // cloud.pcd
  bool occupancy = true;   // occupancy.bt
  bool scene = true;       // scene.json: objects, mass properties, stable poses, camera
  bool cloud_ply = false;  // cloud.ply (the same points as cloud.pcd)

  // "default" (all but ply), "all", or a comma-separated list of npy, png, color, mask, camera,
  // cloud, ply, occupancy, scene.
  static RenderFormats parse(const std::string& list);
  static RenderFormats none();
  static const char* help();
};

enum class CloudFrame { kCamera, kWorld };

struct GRASPSCOPE_EXPORT_API FrameFileOptions {
  RenderFormats formats;
  CloudFrame cloud_frame = CloudFrame::kWorld;
  double octree_resolution = 0.005;  // metres
  // Error (before anything is written) when the octree cannot reach every point of a scene that
  // extends `reach` metres from the origin.
  void validate(double reach) const;
};

// Writes the chosen files of frame into out / prefix ("" or "views/00003/").
GRASPSCOPE_EXPORT_API void write_frame_files(const render::Frame& frame, const render::Scene& scene,
                                             const std::filesystem::path& out,
                                             const std::string& prefix,
                                             const FrameFileOptions& options, Manifest& manifest);

}  // namespace graspscope::exporting
