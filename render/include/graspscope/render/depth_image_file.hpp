// depth.npy files as the toolkit writes and reads them: float32 H x W metres, 0 or NaN where the
// camera has no return.
#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string_view>

#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/render/export.hpp"

namespace graspscope::render {

// The depth image of a camera k: CV_32FC1, k.height x k.width, NaN read as 0. Error naming the
// file for another dtype or shape (its message ending in size_hint, what sets the size: "give
// --intrinsics or --width/--height"), or for a negative or infinite depth.
GRASPSCOPE_RENDER_API cv::Mat read_depth_image(const std::filesystem::path& path,
                                               const CameraIntrinsics& k,
                                               std::string_view size_hint);

}  // namespace graspscope::render
