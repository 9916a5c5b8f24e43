// One datapoint's image out of a Dex-Net image field (N x H x W or N x H x W x C, any numeric
// dtype), for showing: its first channel as H x W float32.
#pragma once

#include <cstddef>
#include <opencv2/core/mat.hpp>
#include <string>

#include "graspscope/core/npy.hpp"
#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

// Error naming source when the field holds no images or row is past its last one.
GRASPSCOPE_SESSIONS_API cv::Mat datapoint_image(const NpyArray& field, std::size_t row,
                                                const std::string& source);

}  // namespace graspscope::sessions
