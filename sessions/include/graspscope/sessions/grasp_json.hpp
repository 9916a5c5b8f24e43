// Grasps as JSON (the "grasps" list of grasps.json and results.json): id, centre [x, y] pixels,
// angle radians, depth and width metres, width_px, contacts [[x1, y1], [x2, y2]] or null.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graspscope/sessions/grasp2d.hpp"

namespace graspscope::sessions {

nlohmann::json grasps_to_json(const std::vector<Grasp2D>& grasps,
                              const render::CameraIntrinsics& k);
// source names the file in errors, which also give the grasp index and key.
std::vector<Grasp2D> grasps_from_json(const nlohmann::json& list, const std::string& source);

}  // namespace graspscope::sessions
