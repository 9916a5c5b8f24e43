#include "graspscope/sessions/gripper.hpp"

#include <cmath>
#include <utility>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {

void Gripper::validate(const std::string& source) const {
  for (const auto& [name, value] : {std::pair{"max_opening", max_opening},
                                    {"jaw_width", jaw_width},
                                    {"jaw_length", jaw_length},
                                    {"jaw_depth", jaw_depth}}) {
    if (!std::isfinite(value) || value <= 0)
      throw Error(source + ": gripper." + name + " must be a positive number of metres, got " +
                  std::to_string(value));
  }
}

nlohmann::json gripper_json(const Gripper& g) {
  return {{"max_opening", g.max_opening},
          {"jaw_width", g.jaw_width},
          {"jaw_length", g.jaw_length},
          {"jaw_depth", g.jaw_depth}};
}

Gripper gripper_from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw Error(source + ": gripper must be an object");
  Gripper g;
  for (auto [key, value] : {std::pair{"max_opening", &g.max_opening},
                            {"jaw_width", &g.jaw_width},
                            {"jaw_length", &g.jaw_length},
                            {"jaw_depth", &g.jaw_depth}}) {
    if (!j.contains(key)) continue;
    if (!j[key].is_number()) throw Error(source + ": gripper." + key + " must be a number");
    *value = j[key].get<double>();
  }
  g.validate(source);
  return g;
}

}  // namespace graspscope::sessions
