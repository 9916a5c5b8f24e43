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

}  // namespace graspscope::sessions
