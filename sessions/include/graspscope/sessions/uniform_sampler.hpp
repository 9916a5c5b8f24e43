// Grasps spread evenly over the image, on and off the object: a grid of centres times a fan of
// angles, or random centres and angles. Grasp-function heatmaps need the off-object grasps too
// (the thesis's hindsight, 5.1.1 and 6), which the antipodal sampler never proposes.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "graspscope/core/random_stream.hpp"
#include "graspscope/sessions/grasp2d.hpp"
#include "graspscope/sessions/sampler_kind.hpp"

namespace graspscope::sessions {

struct GRASPSCOPE_SESSIONS_API UniformSamplerOptions {
  bool grid = true;                   // true: a grid of centres; false: `count` random centres
  int step = 8;                       // pixels between grid centres
  int angles = 8;                     // grid: angles k * pi / angles, k = 0 .. angles - 1
  int min_distance_from_border = 45;  // pixels
  double depth_offset = 0.02;         // metres below the nearest depth at the centre
  int depth_window = 1;               // half-size in pixels of the window for the centre depth
  void validate(const std::string& source) const;
};

struct GRASPSCOPE_SESSIONS_API UniformSample {
  std::vector<Grasp2D> grasps;
  std::vector<bool> on_object;     // per grasp: the centre lies on the mask (all true without one)
  std::size_t rejected_depth = 0;  // centres without depth
  // "N grasps (M on the objects), K centres without depth"
  std::string summary() const;
  // Random centres: where fewer than `asked` grasps were made, one line saying how many and why
  // (centres without depth, or no room inside the border); else empty.
  std::string shortfall(std::size_t asked) const;
  // {"sampler": "uniform", "grasps", "on_object", "rejected_depth", "summary"}
  nlohmann::json to_json() const;
};

// depth: H x W float32 metres; mask: optional H x W uint8/uint16, non-zero = object. count: the
// number of random centres (angle uniform in [0, pi)) when the options ask for no grid;
// max_opening: the gripper's, every grasp's width, metres.
GRASPSCOPE_SESSIONS_API UniformSample sample_uniform_grasps(const cv::Mat& depth,
                                                            const UniformSamplerOptions& options,
                                                            int count, double max_opening,
                                                            RandomStream& random,
                                                            const cv::Mat& mask = cv::Mat());

}  // namespace graspscope::sessions
