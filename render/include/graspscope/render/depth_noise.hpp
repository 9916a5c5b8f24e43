// Depth-camera noise as in Dex-Net 2.0 (gqcnn's training distortion): a multiplicative
// Gamma(shape, scale) factor per image and, with a probability, correlated Gaussian-process noise
// drawn on a coarse grid (H / rescale x W / rescale) and upsampled bicubically; applied only where
// the depth has a return (> 0).
#pragma once

#include <opencv2/core/mat.hpp>
#include <string>

#include "graspscope/core/random_stream.hpp"
#include "graspscope/render/export.hpp"

namespace graspscope::render {

struct GRASPSCOPE_RENDER_API DepthNoise {
  double gamma_shape = 1000.0;
  double gamma_scale = 0.001;   // mean factor = shape * scale = 1
  double gp_sigma = 0.005;      // metres
  double gp_rescale = 4.0;      // the noise grid is H / 4 x W / 4
  double gp_probability = 0.5;  // share of images that get the GP noise
  void validate(const std::string& source) const;
};

struct DepthNoiseApplied {
  double gamma_factor = 1.0;
  bool gp_applied = false;
};

// depth: H x W float32 metres, changed in place.
GRASPSCOPE_RENDER_API DepthNoiseApplied apply_depth_noise(cv::Mat& depth, const DepthNoise& noise,
                                                          RandomStream& random);

}  // namespace graspscope::render
