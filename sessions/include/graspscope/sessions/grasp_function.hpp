// The grasp function (thesis 3.5, Figure 3.5): expected quality over a grid of image positions,
// the best jaw angle per position (or one chosen angle), and the same smoothed by the gripper-pose
// uncertainty kernel, a Gaussian of sigma metres taken to pixels at the grasp depth.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/sessions/antipodal_sampler.hpp"
#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/grasp2d.hpp"

namespace graspscope::sessions {

// E over image positions (thesis Figure 3.5): grasps on a grid of centres, the best of `angles`
// jaw angles per position (or the one angle `angle` when angles is 0), smoothed by the gripper
// pose uncertainty, a Gaussian of sigma metres converted to pixels at the grasp depth.
struct GraspFunctionOptions {
  bool enabled = true;
  int step = 8;                    // pixels between grid centres
  int angles = 8;                  // k * pi / angles; 0: only `angle`
  double angle = 0.0;              // radians, used when angles is 0
  double depth_offset = 0.02;      // metres below the surface at the centre
  double sigma = 0.005;            // metres in the image plane
  bool include_off_object = true;  // smooth over off-object grasps too (the thesis's hindsight)
};

struct GRASPSCOPE_SESSIONS_API GraspFunction {
  int step = 0;            // pixels between grid centres
  Eigen::Vector2d origin;  // pixel (x, y) of grid cell (0, 0); cell (r, c) at origin + step (c, r)
  cv::Mat raw;             // rows x cols float64 E of the best angle; NaN: no depth there
  cv::Mat angle;           // rows x cols float64 radians, the best angle
  cv::Mat on_object;       // rows x cols uint8, 1 where the centre lies on the objects' mask
  cv::Mat smoothed;        // rows x cols float64; NaN where raw is, and off the objects when
                           // they are left out of the smoothing
  double grasp_depth = 0;  // metres: the median grasp depth on the objects, for sigma_px
  double sigma_px = 0;     // the kernel's sigma in image pixels
  std::size_t grasps_scored = 0;
  Eigen::Vector2d raw_peak = Eigen::Vector2d::Zero();       // pixels, argmax of raw
  Eigen::Vector2d smoothed_peak = Eigen::Vector2d::Zero();  // pixels, argmax of smoothed
  double raw_peak_value = 0, smoothed_peak_value = 0;
  Eigen::Vector2d cell_center(int row, int col) const;
};

// E of each grasp, in order.
using GraspFunctionScorer = std::function<std::vector<double>(const std::vector<Grasp2D>& grasps)>;

// depth: H x W float32 metres; mask: H x W uint16 object ids (or empty: every centre is on an
// object). The grid reads the image as the sampler does: centres at least its
// min_distance_from_border from the image border, each centre's depth the nearest return in its
// depth_window.
GRASPSCOPE_SESSIONS_API GraspFunction
compute_grasp_function(const cv::Mat& depth, const cv::Mat& mask, const render::CameraIntrinsics& k,
                       const GraspFunctionOptions& options, double gripper_width,
                       const AntipodalSamplerOptions& sampler, const GraspFunctionScorer& score);

}  // namespace graspscope::sessions
