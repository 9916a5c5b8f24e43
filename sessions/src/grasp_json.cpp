#include "graspscope/sessions/grasp_json.hpp"

#include <cmath>
#include <set>

#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"

namespace graspscope::sessions {
namespace {

nlohmann::json point(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

class GraspReader {
 public:
  GraspReader(const std::string& source, std::size_t index)
      : where_(source + ": grasps[" + std::to_string(index) + "]") {}

  double number(const nlohmann::json& j, const char* key) const {
    if (!j.contains(key)) fail(key, "missing");
    if (!j[key].is_number() || !std::isfinite(j[key].get<double>()))
      fail(key, "must be a finite number");
    return j[key].get<double>();
  }

  Eigen::Vector2d pixel(const nlohmann::json& j, const std::string& key) const {
    if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
      fail(key, "must be [x, y] in pixels");
    return {j[0].get<double>(), j[1].get<double>()};
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw Error(where_ + (key.empty() ? "" : "." + key) + ": " + what);
  }

 private:
  std::string where_;
};

}  // namespace

nlohmann::json grasps_to_json(const std::vector<Grasp2D>& grasps,
                              const render::CameraIntrinsics& k) {
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const Grasp2D& g = grasps[i];
    nlohmann::json contacts = nullptr;
    if (g.contacts) contacts = {point((*g.contacts)[0]), point((*g.contacts)[1])};
    list.push_back({{"id", i},
                    {"center", point(g.center)},
                    {"angle", g.angle},
                    {"depth", g.depth},
                    {"width", g.width},
                    {"width_px", g.width_px(k)},
                    {"contacts", contacts}});
  }
  return list;
}

std::vector<Grasp2D> grasps_from_json(const nlohmann::json& list, const std::string& source) {
  if (!list.is_array()) throw Error(source + ": grasps: expected a list");
  std::vector<Grasp2D> grasps;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const GraspReader read(source, i);
    const nlohmann::json& j = list[i];
    if (!j.is_object()) read.fail("", "expected an object");
    Grasp2D g;
    if (!j.contains("center")) read.fail("center", "missing");
    g.center = read.pixel(j["center"], "center");
    g.angle = read.number(j, "angle");
    g.depth = read.number(j, "depth");
    g.width = read.number(j, "width");
    if (g.depth <= 0) read.fail("depth", "must be positive metres");
    if (g.width <= 0) read.fail("width", "must be positive metres");
    if (j.contains("contacts") && !j["contacts"].is_null()) {
      const auto& c = j["contacts"];
      if (!c.is_array() || c.size() != 2)
        read.fail("contacts", "must be [[x1, y1], [x2, y2]] or null");
      g.contacts = std::array<Eigen::Vector2d, 2>{read.pixel(c[0], "contacts[0]"),
                                                  read.pixel(c[1], "contacts[1]")};
    }
    grasps.push_back(g);
  }
  return grasps;
}

namespace {

render::RigidTransform pose_from_json(const nlohmann::json& j, const std::string& source) {
  auto fail = [&] { throw Error(source + ": expected a 4 x 4 rigid transform (rows)"); };
  if (!j.is_array() || j.size() != 4) fail();
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    if (!j[r].is_array() || j[r].size() != 4) fail();
    for (int c = 0; c < 4; ++c) {
      if (!j[r][c].is_number()) fail();
      m(r, c) = j[r][c].get<double>();
    }
  }
  render::RigidTransform t;
  t.rotation = m.topLeftCorner<3, 3>();
  t.translation = m.topRightCorner<3, 1>();
  if ((t.rotation * t.rotation.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      t.rotation.determinant() < 0 || !m.allFinite())
    throw Error(source + ": the rotation is not a proper rotation matrix");
  return t;
}

double gripper_value(const nlohmann::json& g, const char* key, double fallback,
                     const std::string& source) {
  if (!g.contains(key)) return fallback;
  if (!g[key].is_number()) throw Error(source + ": gripper." + key + " must be a number");
  return g[key].get<double>();
}

}  // namespace

GraspFile read_grasps_file(const std::filesystem::path& path) {
  const nlohmann::json j = read_json_file(path);
  const std::string source = path.string();
  if (!j.is_object() || j.value("schema", "") != "graspscope.grasps/1")
    throw_file_error(path, "not a grasps file (schema graspscope.grasps/1, as `sample` writes)");
  for (const char* key : {"camera", "grasps"})
    if (!j.contains(key)) throw_file_error(path, std::string("missing key '") + key + "'");
  const nlohmann::json& camera = j["camera"];
  if (!camera.is_object() || !camera.contains("intrinsics") ||
      !camera.contains("pose_camera_to_world"))
    throw_file_error(path, "camera must hold intrinsics and pose_camera_to_world");
  GraspFile file;
  file.intrinsics =
      render::intrinsics_from_json(camera["intrinsics"], source + ": camera.intrinsics");
  file.camera_pose =
      pose_from_json(camera["pose_camera_to_world"], source + ": camera.pose_camera_to_world");
  if (j.contains("gripper")) {
    const nlohmann::json& g = j["gripper"];
    if (!g.is_object()) throw_file_error(path, "gripper must be an object");
    file.gripper.max_opening = gripper_value(g, "max_opening", file.gripper.max_opening, source);
    file.gripper.jaw_width = gripper_value(g, "jaw_width", file.gripper.jaw_width, source);
    file.gripper.jaw_length = gripper_value(g, "jaw_length", file.gripper.jaw_length, source);
    file.gripper.jaw_depth = gripper_value(g, "jaw_depth", file.gripper.jaw_depth, source);
    file.gripper.validate(source + ": gripper");
  }
  file.grasps = grasps_from_json(j["grasps"], source);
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
  }
  return file;
}

}  // namespace graspscope::sessions
