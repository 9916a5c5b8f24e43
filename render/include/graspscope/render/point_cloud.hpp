// Depth images as point clouds: deprojection through K, voxel-grid reduction (pcl::VoxelGrid) and
// the field's cloud files, binary PCD as PCL writes it and binary PLY (written here: libpcl_io
// links 29 VTK libraries and adds 0.05 s to every process start; the tests read them with PCL).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/render/export.hpp"
#include "graspscope/render/rigid_transform.hpp"

namespace graspscope::render {

// One point per pixel with depth > 0, in row-major pixel order, camera frame (metres).
GRASPSCOPE_RENDER_API std::vector<Eigen::Vector3f> deproject_depth(
    const cv::Mat& depth, const CameraIntrinsics& intrinsics);
GRASPSCOPE_RENDER_API std::vector<Eigen::Vector3f> transform_points(
    const std::vector<Eigen::Vector3f>& points, const RigidTransform& transform);

// The centroid of the points in each cube of edge `leaf` metres, one point per cube that holds
// any, in an order fixed by the input (pcl::VoxelGrid). The cubes are aligned with the frame's
// origin, as OctoMap's leaves are. Error when leaf is not positive or a point is not finite.
GRASPSCOPE_RENDER_API std::vector<Eigen::Vector3f> voxel_grid_centroids(
    const std::vector<Eigen::Vector3f>& points, double leaf);

// Binary PCD v0.7 and binary little-endian PLY with float x, y, z; atomically.
GRASPSCOPE_RENDER_API void write_pcd(const std::vector<Eigen::Vector3f>& points,
                                     const std::filesystem::path& path);
GRASPSCOPE_RENDER_API void write_ply(const std::vector<Eigen::Vector3f>& points,
                                     const std::filesystem::path& path);

}  // namespace graspscope::render
