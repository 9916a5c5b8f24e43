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

// in_collision (one flag per grasp, or empty) colours the grasps: free green, in collision red.
void write_sampling_figure(const cv::Mat& depth, const sessions::AntipodalSample& sample,
                           const std::vector<bool>& in_collision, const render::CameraIntrinsics& k,
                           const sessions::Gripper& gripper, const std::filesystem::path& png);

}  // namespace graspscope::overlays
