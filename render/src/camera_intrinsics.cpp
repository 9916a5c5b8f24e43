#include "graspscope/render/camera_intrinsics.hpp"

#include <cmath>

#include "graspscope/core/error.hpp"
#include "graspscope/core/input_bounds.hpp"
#include "graspscope/core/json_file.hpp"

namespace graspscope::render {

Eigen::Matrix3d CameraIntrinsics::K() const {
  Eigen::Matrix3d k;
  k << fx, skew, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

Eigen::Vector2d CameraIntrinsics::project(const Eigen::Vector3d& p) const {
  return {fx * p.x() / p.z() + skew * p.y() / p.z() + cx, fy * p.y() / p.z() + cy};
}

Eigen::Vector3d CameraIntrinsics::deproject(const Eigen::Vector2d& pixel, double depth) const {
  const double y = (pixel.y() - cy) / fy;
  const double x = (pixel.x() - cx - skew * y) / fx;
  return {x * depth, y * depth, depth};
}

void CameraIntrinsics::validate(const std::string& source) const {
  auto require = [&](bool ok, const std::string& what) {
    if (!ok) throw Error(source + ": " + what);
  };
  for (const auto& [name, value] :
       {std::pair{"fx", fx}, {"fy", fy}, {"cx", cx}, {"cy", cy}, {"skew", skew}}) {
    require(within_bound(value, kMaxPixels),
            std::string(name) + " must be finite pixels within +-1e6");
  }
  require(fx > 0 && fy > 0, "focal lengths fx, fy must be positive pixels, got " +
                                std::to_string(fx) + ", " + std::to_string(fy));
  require(width > 0 && height > 0 && width <= 16384 && height <= 16384,
          "image size must be 1..16384 pixels, got " + std::to_string(width) + " x " +
              std::to_string(height));
}

CameraIntrinsics primesense_intrinsics() { return CameraIntrinsics{}; }

CameraIntrinsics intrinsics_from_json(const nlohmann::json& j, const std::string& source) {
  auto fail = [&](const std::string& what) { throw Error(source + ": " + what); };
  if (!j.is_object()) fail("expected a JSON object with _fx, _fy, _cx, _cy, _width, _height");
  auto number = [&](const char* key, bool required) -> double {
    if (!j.contains(key)) {
      if (required) fail(std::string("missing key '") + key + "'");
      return 0.0;
    }
    if (!j[key].is_number()) fail(std::string("key '") + key + "' must be a number");
    return j[key].get<double>();
  };
  CameraIntrinsics intr;
  intr.fx = number("_fx", true);
  intr.fy = j.contains("_fy") ? number("_fy", true) : intr.fx;
  intr.cx = number("_cx", true);
  intr.cy = number("_cy", true);
  intr.skew = number("_skew", false);
  const double width = number("_width", true), height = number("_height", true);
  if (width != std::floor(width) || height != std::floor(height) || width < 1 || height < 1 ||
      width > 16384 || height > 16384)
    fail("_width and _height must be whole numbers of pixels in 1..16384");
  intr.width = static_cast<int>(width);
  intr.height = static_cast<int>(height);
  if (j.contains("_frame")) {
    if (!j["_frame"].is_string()) fail("key '_frame' must be a string");
    intr.frame = j["_frame"].get<std::string>();
  }
  intr.validate(source);
  return intr;
}

CameraIntrinsics read_intrinsics(const std::filesystem::path& path) {
  return intrinsics_from_json(read_json_file(path), path.string());
}

nlohmann::json intrinsics_json(const CameraIntrinsics& intr) {
  return {{"_fx", intr.fx},       {"_fy", intr.fy},       {"_cx", intr.cx},
          {"_cy", intr.cy},       {"_skew", intr.skew},   {"_height", intr.height},
          {"_width", intr.width}, {"_frame", intr.frame}, {"_K", 0}};
}

void write_intrinsics(const CameraIntrinsics& intr, const std::filesystem::path& path) {
  write_json_file(path, intrinsics_json(intr));
}

}  // namespace graspscope::render
