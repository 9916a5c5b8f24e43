// Parallel-jaw gripper geometry, with ABB YuMi-like defaults (the thesis's gripper): used by the
// samplers (maximum opening), the collision check (jaw boxes) and the figures (glyph sizes).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

struct GRASPSCOPE_SESSIONS_API Gripper {
  double max_opening = 0.05;  // metres between the jaws' inner faces, fully open
  double jaw_width = 0.005;   // metres: each jaw's thickness along the jaw axis
  double jaw_length = 0.02;   // metres: each jaw's extent across the jaw axis
  double jaw_depth = 0.03;    // metres: how far the jaws reach below the palm, along the approach
  // Error naming source and the parameter when a value is not a positive number of metres.
  void validate(const std::string& source) const;
};

// The "gripper" block of grasps.json and results.json; a missing key keeps its default.
GRASPSCOPE_SESSIONS_API nlohmann::json gripper_json(const Gripper& gripper);
// Error naming source and the key when a value is not a positive number of metres.
GRASPSCOPE_SESSIONS_API Gripper gripper_from_json(const nlohmann::json& j,
                                                  const std::string& source);

}  // namespace graspscope::sessions
