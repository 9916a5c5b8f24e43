// The stages of the antipodal sampler as one figure (thesis Figure 5.1): (A) the edge map,
// (B) the edge points with their normals, (C) the candidate grasps, each over the depth image,
// cropped to the region the edges cover. PNG, drawn with cairo.
#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/sessions/antipodal_sampler.hpp"
#include "graspscope/sessions/gripper.hpp"

namespace graspscope::overlays {

void write_sampling_figure(const cv::Mat& depth, const sessions::AntipodalSample& sample,
                           const render::CameraIntrinsics& k, const sessions::Gripper& gripper,
                           const std::filesystem::path& png);

}  // namespace graspscope::overlays
