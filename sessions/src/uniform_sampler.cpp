#include "graspscope/sessions/uniform_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "depth_window.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::sessions {

void UniformSamplerOptions::validate(const std::string& source) const {
  auto require = [&](bool ok, const std::string& what) {
    if (!ok) throw Error(source + ": uniform_sampler." + what);
  };
  require(step >= 1, "step must be >= 1 pixel");
  require(angles >= 1, "angles must be >= 1");
  require(min_distance_from_border >= 0, "min_distance_from_border must be >= 0 pixels");
  require(std::isfinite(depth_offset), "depth_offset must be a finite number of metres");
  require(depth_window >= 0, "depth_window must be >= 0 pixels");
}

std::string UniformSample::summary() const {
  const auto on = std::count(on_object.begin(), on_object.end(), true);
  return std::to_string(grasps.size()) + " grasps (" + std::to_string(on) + " on the objects), " +
         std::to_string(rejected_depth) + " centres without depth";
}

std::string UniformSample::shortfall(std::size_t asked) const {
  if (grasps.size() >= asked) return "";
  return std::to_string(grasps.size()) + " of " + std::to_string(asked) +
         " uniform grasps asked; " +
         (rejected_depth > 0 ? std::to_string(rejected_depth) +
                                   " random centres had no depth within sampler.uniform."
                                   "depth_window pixels"
                             : std::string("the image leaves no centre inside sampler.uniform."
                                           "min_distance_from_border"));
}

nlohmann::json UniformSample::to_json() const {
  return {{"sampler", "uniform"},
          {"grasps", grasps.size()},
          {"on_object", std::count(on_object.begin(), on_object.end(), true)},
          {"rejected_depth", rejected_depth},
          {"summary", summary()}};
}

UniformSample sample_uniform_grasps(const cv::Mat& depth, const UniformSamplerOptions& o, int count,
                                    double max_opening, RandomStream& random, const cv::Mat& mask) {
  o.validate("uniform sampler");
  if (count < 0) throw Error("uniform sampler: count must be >= 0, got " + std::to_string(count));
  if (!std::isfinite(max_opening) || max_opening <= 0)
    throw Error("gripper.max_opening must be positive metres, got " + std::to_string(max_opening));
  GS_CHECK(depth.type() == CV_32FC1, "depth must be float32");
  GS_CHECK(mask.empty() || mask.size() == depth.size(), "mask must match the depth image");
  UniformSample result;
  const int b = o.min_distance_from_border;
  auto add = [&](const Eigen::Vector2d& centre, double angle) {
    const double surface = nearest_depth(depth, centre, o.depth_window);
    if (!(surface > 0)) {
      ++result.rejected_depth;
      return;
    }
    Grasp2D g;
    g.center = centre;
    g.angle = angle;
    g.depth = surface + o.depth_offset;
    g.width = max_opening;
    result.grasps.push_back(g);
    result.on_object.push_back(on_mask(mask, static_cast<int>(std::lround(centre.y())),
                                       static_cast<int>(std::lround(centre.x()))));
  };
  if (o.grid) {
    for (int y = b; y < depth.rows - b; y += o.step) {
      for (int x = b; x < depth.cols - b; x += o.step) {
        for (int a = 0; a < o.angles; ++a) add({x, y}, std::numbers::pi * a / o.angles);
      }
    }
    return result;
  }
  if (depth.cols - 2 * b <= 0 || depth.rows - 2 * b <= 0) return result;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d centre(random.uniform(b, depth.cols - b),
                                 random.uniform(b, depth.rows - b));
    add(centre, random.uniform(0.0, std::numbers::pi));
  }
  return result;
}

}  // namespace graspscope::sessions
