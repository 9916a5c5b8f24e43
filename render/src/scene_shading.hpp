// How every back end shades a scene, so that their colour images agree: one albedo per object id
// and one for the table, a background, and Lambert shading under a head light at the camera
// (albedo x (ambient + (1 - ambient) |n . view|), with the flat normal of the surface hit).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace graspscope::render {

inline constexpr float kAmbient = 0.2f;

// Muted colours, distinguishable, by object id (>= 1), in RGB.
inline Eigen::Vector3f object_albedo(std::uint16_t id) {
  static const std::array<Eigen::Vector3f, 6> palette = {
      Eigen::Vector3f(0.85f, 0.55f, 0.25f), Eigen::Vector3f(0.30f, 0.55f, 0.85f),
      Eigen::Vector3f(0.45f, 0.75f, 0.35f), Eigen::Vector3f(0.80f, 0.35f, 0.45f),
      Eigen::Vector3f(0.65f, 0.50f, 0.85f), Eigen::Vector3f(0.85f, 0.80f, 0.30f)};
  return palette[(id - 1u) % palette.size()];
}

inline const Eigen::Vector3f kTableAlbedo(0.62f, 0.62f, 0.60f);
inline const Eigen::Vector3f kBackground(0.08f, 0.08f, 0.1f);  // where nothing is hit, RGB

}  // namespace graspscope::render
