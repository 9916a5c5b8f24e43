// Flying (mixed) pixels of real depth images: a pixel that straddles a depth discontinuity sees
// both the foreground and the background and reports a depth between the two, a point floating in
// free space that collision checks would take for an obstacle.
#pragma once

#include <cstddef>
#include <opencv2/core/mat.hpp>

#include "graspscope/render/export.hpp"

namespace graspscope::render {

// The default step, as a share of a pixel's depth, above which two adjacent pixels are not one
// surface: 2 % is 1.2 cm at 0.6 m, which at a focal length of 525 px (PrimeSense) is a surface
// seen within 5 degrees of grazing, where depth sensors return little anyway.
inline constexpr double kFlyingPixelStep = 0.02;

// The rule: a pixel is flying when, along its row, its column or one of its diagonals, both
// neighbours have depth and it lies between them, farther than step * its depth from each: a
// step on both sides. A step on one side only is the edge of a surface and stays, and so does a
// pixel in front of or behind both neighbours (a thin object). Decided on the input image, so the
// result does not depend on the scan order; pixels outside the image count as no return.
// depth: H x W float32 metres, changed in place: flying pixels become 0 (no return, which
// deproject_depth skips). Returns how many pixels were removed. Error when step is not positive.
GRASPSCOPE_RENDER_API std::size_t remove_flying_pixels(cv::Mat& depth,
                                                       double step = kFlyingPixelStep);

}  // namespace graspscope::render
