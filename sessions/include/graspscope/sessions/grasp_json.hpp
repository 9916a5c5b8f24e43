// Grasps as JSON, the one form of a grasp in grasps.json and results.json: centre [x, y] pixels,
// angle radians, depth and width metres, width_px, jaws [[x1, y1], [x2, y2]] (the jaw tips'
// pixels), contacts [[x1, y1], [x2, y2]] or null; a list also gives each grasp's id. And the
// grasps.json file, its writer beside its reader.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/grasp2d.hpp"
#include "graspscope/sessions/gripper.hpp"

namespace graspscope::sessions {

GRASPSCOPE_SESSIONS_API nlohmann::json grasp_json(const Grasp2D& grasp,
                                                  const render::CameraIntrinsics& k);
// where names the grasp in errors ("FILE: grasps[3]"), which also give the key.
GRASPSCOPE_SESSIONS_API Grasp2D grasp_from_json(const nlohmann::json& j, const std::string& where);

// ids[i] is grasp i's id; the list index where ids is empty.
GRASPSCOPE_SESSIONS_API nlohmann::json grasps_to_json(const std::vector<Grasp2D>& grasps,
                                                      const render::CameraIntrinsics& k,
                                                      const std::vector<std::int64_t>& ids = {});
// source names the file in errors, which also give the grasp index and key.
GRASPSCOPE_SESSIONS_API std::vector<Grasp2D> grasps_from_json(const nlohmann::json& list,
                                                              const std::string& source);

// A grasps.json file (schema graspscope.grasps/1) as `sample` writes it: the grasps with their
// ids (unique integers >= 0; the list index where a grasp has none), the camera, the gripper,
// and, when the grasps were checked, each one's collision and the sampler's diagnostics; and the
// sampling's warnings.
struct GraspFile {
  std::vector<Grasp2D> grasps;
  std::vector<std::int64_t> ids;
  render::CameraIntrinsics intrinsics;
  render::RigidTransform camera_pose;  // camera -> world
  Gripper gripper;
  std::string collision_check;        // "mesh" or "occupancy"; empty when not checked
  std::string unknown_space;          // an occupancy check's unseen space: "occupied" or "free"
  std::vector<bool> in_collision;     // per grasp, when checked
  nlohmann::json diagnostics;         // the sampler's per-stage counts, null when not known
  std::vector<std::string> warnings;  // what the sampling warned of (a shortfall, holes, ...)
};
GRASPSCOPE_SESSIONS_API nlohmann::json grasp_file_json(const GraspFile& file);
GRASPSCOPE_SESSIONS_API void write_grasps_file(const GraspFile& file,
                                               const std::filesystem::path& path);
GRASPSCOPE_SESSIONS_API GraspFile read_grasps_file(const std::filesystem::path& path);

}  // namespace graspscope::sessions
