#include "graspscope/sessions/grasp_json.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <utility>

#include "graspscope/core/error.hpp"
#include "graspscope/core/input_bounds.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/render/camera_json.hpp"

namespace graspscope::sessions {
namespace {

nlohmann::json point(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

class GraspReader {
 public:
  explicit GraspReader(std::string where) : where_(std::move(where)) {}

  double number(const nlohmann::json& j, const char* key) const {
    if (!j.contains(key)) fail(key, "missing");
    if (!j[key].is_number() || !std::isfinite(j[key].get<double>()))
      fail(key, "must be a finite number");
    return j[key].get<double>();
  }

  // A finite number whose magnitude is at most bound (input_bounds.hpp).
  double bounded(const nlohmann::json& j, const char* key, double bound, const char* unit) const {
    const double value = number(j, key);
    if (std::abs(value) > bound)
      fail(key,
           "must be within +-" + number_text(bound) + " " + unit + ", got " + number_text(value));
    return value;
  }

  Eigen::Vector2d pixel(const nlohmann::json& j, const std::string& key) const {
    if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
      fail(key, "must be [x, y] in pixels");
    const Eigen::Vector2d p(j[0].get<double>(), j[1].get<double>());
    if (!within_bound(p.x(), kMaxPixels) || !within_bound(p.y(), kMaxPixels))
      fail(key, "must be finite pixels within +-" + number_text(kMaxPixels));
    return p;
  }

  static std::string number_text(double value) {
    std::ostringstream text;
    text << value;
    return text.str();
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw Error(where_ + (key.empty() ? "" : "." + key) + ": " + what);
  }

 private:
  std::string where_;
};

}  // namespace

nlohmann::json grasp_json(const Grasp2D& g, const render::CameraIntrinsics& k) {
  const auto [p1, p2] = g.endpoints(k);
  nlohmann::json contacts = nullptr;
  if (g.contacts) contacts = {point((*g.contacts)[0]), point((*g.contacts)[1])};
  return {{"center", point(g.center)}, {"angle", g.angle},
          {"depth", g.depth},          {"width", g.width},
          {"width_px", g.width_px(k)}, {"jaws", {point(p1), point(p2)}},
          {"contacts", contacts}};
}

Grasp2D grasp_from_json(const nlohmann::json& j, const std::string& where) {
  const GraspReader read(where);
  if (!j.is_object()) read.fail("", "expected an object");
  Grasp2D g;
  if (!j.contains("center")) read.fail("center", "missing");
  g.center = read.pixel(j["center"], "center");
  g.angle = read.bounded(j, "angle", kMaxRadians, "radians");
  g.depth = read.bounded(j, "depth", kMaxMetres, "metres");
  g.width = read.bounded(j, "width", kMaxMetres, "metres");
  if (g.depth <= 0) read.fail("depth", "must be positive metres");
  if (g.width <= 0) read.fail("width", "must be positive metres");
  if (j.contains("contacts") && !j["contacts"].is_null()) {
    const auto& c = j["contacts"];
    if (!c.is_array() || c.size() != 2)
      read.fail("contacts", "must be [[x1, y1], [x2, y2]] or null");
    g.contacts = std::array<Eigen::Vector2d, 2>{read.pixel(c[0], "contacts[0]"),
                                                read.pixel(c[1], "contacts[1]")};
  }
  return g;
}

nlohmann::json grasps_to_json(const std::vector<Grasp2D>& grasps, const render::CameraIntrinsics& k,
                              const std::vector<std::int64_t>& ids) {
  GS_CHECK(ids.empty() || ids.size() == grasps.size(), "an id for every grasp");
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    nlohmann::json g = {{"id", ids.empty() ? static_cast<std::int64_t>(i) : ids[i]}};
    g.update(grasp_json(grasps[i], k));
    list.push_back(std::move(g));
  }
  return list;
}

std::vector<Grasp2D> grasps_from_json(const nlohmann::json& list, const std::string& source) {
  if (!list.is_array()) throw Error(source + ": grasps: expected a list");
  std::vector<Grasp2D> grasps;
  for (std::size_t i = 0; i < list.size(); ++i)
    grasps.push_back(grasp_from_json(list[i], source + ": grasps[" + std::to_string(i) + "]"));
  return grasps;
}

nlohmann::json grasp_file_json(const GraspFile& file) {
  GS_CHECK(file.in_collision.empty() || file.in_collision.size() == file.grasps.size(),
           "a collision flag for every grasp");
  nlohmann::json grasps = grasps_to_json(file.grasps, file.intrinsics, file.ids);
  for (std::size_t i = 0; i < file.in_collision.size(); ++i)
    grasps[i]["collision"] = static_cast<bool>(file.in_collision[i]);
  nlohmann::json j = {{"schema", "graspscope.grasps/1"},
                      {"camera", render::camera_json(file.intrinsics, file.camera_pose)},
                      {"gripper", gripper_json(file.gripper)}};
  if (!file.collision_check.empty()) j["collision_check"] = file.collision_check;
  if (!file.unknown_space.empty()) j["unknown_space"] = file.unknown_space;
  if (!file.diagnostics.is_null()) j["diagnostics"] = file.diagnostics;
  j["warnings"] = file.warnings;
  j["grasps"] = std::move(grasps);
  return j;
}

void write_grasps_file(const GraspFile& file, const std::filesystem::path& path) {
  write_json_file(path, grasp_file_json(file));
}

GraspFile read_grasps_file(const std::filesystem::path& path) {
  const nlohmann::json j = read_json_file(path);
  const std::string source = path.string();
  if (!has_schema(j, "graspscope.grasps/1"))
    throw_file_error(path, "not a grasps file (schema graspscope.grasps/1, as `sample` writes)");
  for (const char* key : {"camera", "grasps"})
    if (!j.contains(key)) throw_file_error(path, std::string("missing key '") + key + "'");
  GraspFile file;
  const render::CameraView camera = render::camera_from_json(j["camera"], source);
  file.intrinsics = camera.intrinsics;
  file.camera_pose = camera.pose;
  if (j.contains("gripper")) file.gripper = gripper_from_json(j["gripper"], source);
  file.grasps = grasps_from_json(j["grasps"], source);
  if (j.contains("collision_check")) {
    if (!j["collision_check"].is_string())
      throw_file_error(path, "collision_check must be a string");
    file.collision_check = j["collision_check"].get<std::string>();
  }
  if (j.contains("unknown_space")) {
    if (!j["unknown_space"].is_string()) throw_file_error(path, "unknown_space must be a string");
    file.unknown_space = j["unknown_space"].get<std::string>();
  }
  if (j.contains("diagnostics")) file.diagnostics = j["diagnostics"];
  if (j.contains("warnings")) {
    const nlohmann::json& warnings = j["warnings"];
    if (!warnings.is_array() ||
        !std::all_of(warnings.begin(), warnings.end(), [](auto& w) { return w.is_string(); }))
      throw_file_error(path, "warnings must be a list of strings");
    file.warnings = warnings.get<std::vector<std::string>>();
  }
  std::set<std::int64_t> seen;
  for (std::size_t i = 0; i < file.grasps.size(); ++i) {
    const nlohmann::json& g = j["grasps"][i];
    std::int64_t id = static_cast<std::int64_t>(i);
    if (g.contains("id")) {
      if (!g["id"].is_number_integer() || g["id"].get<std::int64_t>() < 0)
        throw_file_error(path, "grasps[" + std::to_string(i) + "].id must be an integer >= 0");
      id = g["id"].get<std::int64_t>();
    }
    if (!seen.insert(id).second)
      throw_file_error(path,
                       "grasps[" + std::to_string(i) + "].id " + std::to_string(id) + " repeats");
    file.ids.push_back(id);
    if (g.contains("collision")) {
      if (!g["collision"].is_boolean())
        throw_file_error(path, "grasps[" + std::to_string(i) + "].collision must be true or false");
      file.in_collision.push_back(g["collision"].get<bool>());
    }
  }
  if (!file.in_collision.empty() && file.in_collision.size() != file.grasps.size())
    throw_file_error(path, "collision is given for some grasps, not all");
  return file;
}

}  // namespace graspscope::sessions
