// Holes in real depth images (pixels without a return: 0) filled from their surroundings, as
// gqcnn does before it samples (autolab_core's DepthImage.inpaint): edges and normals are then
// found on surfaces, not on the outlines of a sensor's shadows.
#pragma once

#include <cstddef>
#include <opencv2/core/mat.hpp>

#include "graspscope/render/export.hpp"
namespace graspscope::render {

// Pixels of an H x W float32 depth image without a return (0, or NaN).
GRASPSCOPE_RENDER_API std::size_t count_no_return(const cv::Mat& depth);

// A copy of depth (H x W float32 metres) with every pixel without a return filled by OpenCV's
// Telea inpainting (radius 3 px) of the image at half resolution, as autolab_core does; pixels
// with a return keep their depth exactly. An image without any return comes back unchanged.
GRASPSCOPE_RENDER_API cv::Mat inpaint_depth(const cv::Mat& depth);

}  // namespace graspscope::render
