// Depth images and their segmentation masks as the field stores them in .npy files: H x W, H x W x
// 1 (autolab_core's DepthImage) or 1 x H x W; float32 or float64 metres, or uint16 in units of a
// scale (millimetres by default, as PrimeSense-style sensors store them); 0 or NaN where the camera
// has no return.
#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string_view>

#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/render/export.hpp"

namespace graspscope::render {

// Metres per unit of a uint16 depth image: millimetres.
inline constexpr double kUint16DepthScale = 0.001;

// The depth image of a camera k: CV_32FC1, k.height x k.width metres, NaN read as 0; uint16
// values times uint16_scale. Error naming the file for another dtype or shape (its message ending
// in size_hint, what sets the size: "give --intrinsics or --width/--height"), or for a negative or
// infinite depth.
GRASPSCOPE_RENDER_API cv::Mat read_depth_image(const std::filesystem::path& path,
                                               const CameraIntrinsics& k,
                                               std::string_view size_hint,
                                               double uint16_scale = kUint16DepthScale);

// A segmentation mask for a depth image of camera k (gqcnn's segmask): .npy of H x W (or with a
// channel axis of 1) bool, uint8, uint16 or int32 object ids, or an 8- or 16-bit grey .png;
// non-zero = object. CV_16UC1. Error naming the file for another type or shape, or ids outside
// 0..65535.
GRASPSCOPE_RENDER_API cv::Mat read_mask_image(const std::filesystem::path& path,
                                              const CameraIntrinsics& k);

}  // namespace graspscope::render
