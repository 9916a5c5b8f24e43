#include "graspscope/sessions/grasp_json.hpp"

#include <cmath>

#include "graspscope/core/error.hpp"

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

}  // namespace graspscope::sessions
