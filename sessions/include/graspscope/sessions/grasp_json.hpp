// Grasps as JSON (the "grasps" list of grasps.json and results.json): id, centre [x, y] pixels,
// angle radians, depth and width metres, width_px, contacts [[x1, y1], [x2, y2]] or null.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graspscope/sessions/grasp2d.hpp"
#include "graspscope/sessions/gripper.hpp"

namespace graspscope::sessions {

nlohmann::json grasps_to_json(const std::vector<Grasp2D>& grasps,
                              const render::CameraIntrinsics& k);
// source names the file in errors, which also give the grasp index and key.
std::vector<Grasp2D> grasps_from_json(const nlohmann::json& list, const std::string& source);

// A grasps.json file (schema graspscope.grasps/1) as `sample` writes it: the grasps with their
// ids (unique integers >= 0; the list index where a grasp has none), the camera and the gripper.
struct GraspFile {
  std::vector<Grasp2D> grasps;
  std::vector<std::int64_t> ids;
  render::CameraIntrinsics intrinsics;
  render::RigidTransform camera_pose;  // camera -> world
  Gripper gripper;
};
GraspFile read_grasps_file(const std::filesystem::path& path);

}  // namespace graspscope::sessions
