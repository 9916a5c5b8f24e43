// gqcnn's antipodal depth-image grasp sampler: edges where the smoothed, downsampled depth
// gradient is steep (or on the outline of missing depth), 2-D contact normals from the depth
// gradient, pairs of edge pixels whose normals oppose within the friction cone and that fit in the
// gripper, then seeded rejection sampling of grasp centres and depths. Every stage's counts are
// kept, so that "no grasps" says which stage dropped them.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "graspscope/core/random_stream.hpp"
#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/sessions/grasp2d.hpp"

namespace graspscope::sessions {

// How contact normals are estimated at edge pixels.
enum class NormalEstimate {
  kImageGradient,     // gqcnn: the direction of the depth gradient at the pixel
  kSmoothedGradient,  // the dominant gradient direction over a Gaussian neighbourhood
                      // (structure tensor), robust to depth noise
  kCurvature,         // the thesis's future work (6.1): second-order edge information, the
                      // principal curvature direction of the depth smoothed by a Gaussian
};

// Defaults: gqcnn's Dex-Net 2.0 replication configuration.
struct GRASPSCOPE_SESSIONS_API AntipodalSamplerOptions {
  double friction = 0.8;                     // friction coefficient mu of the cone test
  double depth_gradient_threshold = 0.0025;  // metres per (downsampled) pixel
  double gaussian_sigma = 1.0;               // pixels, smoothing before the gradient
  int downsample = 2;                        // edge detection on an image this many times smaller
  int max_rejection_samples = 4000;          // distinct antipodal pairs drawn at most
  int min_distance_from_border = 45;         // pixels between the grasp centre and the image border
  double min_depth_offset = 0.005;           // metres below the nearest depth at the centre
  double max_depth_offset = 0.04;
  double min_grasp_distance = 2.5;  // pixels + angle_distance_weight * radians between grasps
  double angle_distance_weight = 5.0;
  int depth_window = 1;  // half-size in pixels of the window for the centre depth
  NormalEstimate normals = NormalEstimate::kImageGradient;
  double normal_sigma = 3.0;  // pixels, the Gaussian of kSmoothedGradient and kCurvature
  // Fill pixels without a return (render::inpaint_depth) before edges and normals are found, as
  // gqcnn does; contacts and centre depths still come from returns only.
  bool inpaint = true;
  void validate(const std::string& source) const;
};

struct GRASPSCOPE_SESSIONS_API SamplerDiagnostics {
  std::size_t edge_pixels = 0;                 // steep-gradient or missing-depth pixels kept
  std::size_t edge_pixels_off_mask = 0;        // dropped because outside the object mask
  std::size_t edge_pixels_without_normal = 0;  // dropped: the smoothed depth is flat there
  std::size_t edge_pixels_without_return = 0;  // dropped: the camera has no depth there
  std::size_t pixels_without_return = 0;       // of the whole image (holes, background)
  std::size_t pairs = 0;                       // ordered pairs of distinct edge pixels
  std::size_t pairs_within_width = 0;          // closer than the gripper opening in pixels
  std::size_t pairs_opposed = 0;       // ... with normals opposed within the friction cone's angle
  std::size_t pairs_antipodal = 0;     // ... and both normals inside the friction cone of the axis
  std::size_t draws = 0;               // antipodal pairs drawn
  std::size_t rejected_width = 0;      // contacts farther apart in 3-D than the opening
  std::size_t rejected_border = 0;     // centre closer to the image border than allowed
  std::size_t rejected_depth = 0;      // no depth at the centre
  std::size_t rejected_too_close = 0;  // too close to a grasp already kept
  std::size_t accepted = 0;
  // One line: what each stage kept, and, when nothing was kept, the stage that dropped it all.
  std::string summary() const;
  // Where fewer than `asked` grasps were kept, one line: how many, and the stage that ran dry
  // (a stage before the draws that left no antipodal pair, or the draws: the antipodal pairs all
  // drawn or sampler.max_rejection_samples spent, with what rejected them); else empty.
  std::string shortfall(std::size_t asked) const;
  nlohmann::json to_json() const;
};

struct EdgePoint {
  Eigen::Vector2d pixel;   // (x, y), full resolution
  Eigen::Vector2d normal;  // unit, image plane, pointing towards increasing depth (off the object)
};

struct AntipodalSample {
  std::vector<Grasp2D> grasps;
  SamplerDiagnostics diagnostics;
  std::vector<EdgePoint> edges;  // the sampler's edge points with their normals (thesis Figure 5.1)
  cv::Mat inpainted;  // the depth its edges were found on, when holes were filled; else empty
};

// depth: H x W float32 metres (0 = no return); mask: optional H x W uint8/uint16, non-zero =
// object.
// max_opening: the gripper's, metres; the widest grasp, and every grasp's width.
GRASPSCOPE_SESSIONS_API AntipodalSample
sample_antipodal_grasps(const cv::Mat& depth, const render::CameraIntrinsics& k, int num_grasps,
                        const AntipodalSamplerOptions& options, double max_opening,
                        RandomStream& random, const cv::Mat& mask = cv::Mat());

}  // namespace graspscope::sessions
