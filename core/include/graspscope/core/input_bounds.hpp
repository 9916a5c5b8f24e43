// The documented bounds of the numbers a user gives (files and options), checked before any
// computation so that an extreme value is bad input (exit 2), never an overflow, a sanitizer
// report or an internal check further down. docs/formats.md lists them.
#pragma once

#include <cmath>

namespace graspscope {

// Any coordinate, translation, depth or width in metres: |v| <= 1 km.
inline constexpr double kMaxMetres = 1e3;
// Depths of a depth image: 0 (or NaN) is a missing pixel, otherwise within [0.1 mm, 1 km].
inline constexpr double kMinDepthMetres = 1e-4;
// Pixel coordinates (grasp centres, contacts, principal points) and focal lengths: |v| <= 10^6.
inline constexpr double kMaxPixels = 1e6;
// Angles in radians: |v| <= 1000 (any turn; larger values lose their precision).
inline constexpr double kMaxRadians = 1e3;

// Finite and |value| <= bound.
inline bool within_bound(double value, double bound) {
  return std::isfinite(value) && std::abs(value) <= bound;
}

}  // namespace graspscope
