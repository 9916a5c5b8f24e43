#include "graspscope/render/point_cloud.hpp"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include "graspscope/core/error.hpp"
#include "test_support.hpp"

namespace graspscope::render {
namespace {

TEST(PointCloud, DeprojectsValidPixelsThroughK) {
  const CameraIntrinsics k = primesense_intrinsics();
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.0));
  depth.at<float>(239, 319) = 0.5f;  // on the axis at x = 319, 0.5 pixel left of cx
  depth.at<float>(10, 600) = 0.8f;
  depth.at<float>(11, 600) = std::numeric_limits<float>::quiet_NaN();
  const auto points = deproject_depth(depth, k);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_NEAR(points[0].x(), (600 - 319.5) / 525.0 * 0.8, 1e-6);  // row-major pixel order
  EXPECT_NEAR(points[0].y(), (10 - 239.5) / 525.0 * 0.8, 1e-6);
  EXPECT_NEAR(points[1].x(), -0.5 / 525.0 * 0.5, 1e-7);
  EXPECT_NEAR(points[1].z(), 0.5, 1e-7);
}

TEST(PointCloud, VoxelGridKeepsOneCentroidPerCubeAlignedWithTheOrigin) {
  // 1 cm cubes: 4 mm and 6 mm lie in different cubes, so do -1 mm and 1 mm.
  const std::vector<Eigen::Vector3f> points = {{0.001f, 0.001f, 0.001f},
                                               {0.003f, 0.005f, 0.001f},
                                               {0.012f, 0.001f, 0.001f},
                                               {-0.001f, 0.002f, 0.004f},
                                               {0.014f, 0.003f, 0.009f}};
  auto cubes = voxel_grid_centroids(points, 0.01);
  ASSERT_EQ(cubes.size(), 3u);
  std::sort(cubes.begin(), cubes.end(), [](const auto& a, const auto& b) { return a.x() < b.x(); });
  EXPECT_TRUE(cubes[0].isApprox(points[3]));
  EXPECT_TRUE(cubes[1].isApprox(Eigen::Vector3f(0.002f, 0.003f, 0.001f)));
  EXPECT_TRUE(cubes[2].isApprox(Eigen::Vector3f(0.013f, 0.002f, 0.005f)));
  EXPECT_TRUE(voxel_grid_centroids({}, 0.01).empty());
  EXPECT_THROW(voxel_grid_centroids(points, 0.0), Error);
  EXPECT_THROW(voxel_grid_centroids({{0.0f, std::nanf(""), 0.0f}}, 0.01), Error);
}

TEST(PointCloud, VoxelGridReducesCloudsTooWideForPclsCubeNumbers) {
  // 300 m at 1 mm is 3e5 cubes a side, far beyond pcl::VoxelGrid's 32-bit cube numbers: the cloud
  // is reduced in parts, not returned whole.
  std::vector<Eigen::Vector3f> points;
  for (const float x : {-150.0f, 0.0f, 150.0f}) {
    for (const float y : {-150.0f, 150.0f}) {
      points.emplace_back(x + 0.0002f, y + 0.0002f, 0.0002f);
      points.emplace_back(x + 0.0006f, y + 0.0004f, 0.0008f);
    }
  }
  const auto cubes = voxel_grid_centroids(points, 0.001);
  ASSERT_EQ(cubes.size(), 6u);
  for (const auto& c : cubes) EXPECT_NEAR(c.z(), 0.0005f, 1e-6f);
}

TEST(PointCloud, PcdAndPlyFilesRoundTrip) {
  testing::ScratchDir dir;
  const std::vector<Eigen::Vector3f> points = {
      {0.1f, -0.2f, 0.7f}, {0.0f, 0.0f, 0.65f}, {1e-3f, 2e-3f, 0.5f}};
  RigidTransform t = look_at({0, 0, 0.7}, {0, 0, 0});
  const auto world = transform_points(points, t);
  EXPECT_NEAR(world[1].z(), 0.05f, 1e-6);  // 0.65 below a camera at 0.7
  // PCL's own readers are the reference for both formats.
  write_pcd(points, dir / "c.pcd");
  pcl::PointCloud<pcl::PointXYZ> pcd;
  ASSERT_EQ(pcl::io::loadPCDFile((dir / "c.pcd").string(), pcd), 0);
  ASSERT_EQ(pcd.size(), 3u);
  EXPECT_EQ(pcd[0].getVector3fMap(), points[0]);
  EXPECT_EQ(pcd[2].getVector3fMap(), points[2]);
  write_ply(points, dir / "c.ply");
  pcl::PointCloud<pcl::PointXYZ> ply;
  ASSERT_EQ(pcl::io::loadPLYFile((dir / "c.ply").string(), ply), 0);
  ASSERT_EQ(ply.size(), 3u);
  EXPECT_EQ(ply[1].getVector3fMap(), points[1]);
  // An independent reader: numpy on the binary PLY body.
  const auto result = testing::run_python(R"(
import sys, numpy as np
data = open(sys.argv[1], "rb").read()
head, body = data.split(b"end_header\n", 1)
assert b"binary_little_endian" in head and b"element vertex 3" in head, head
xyz = np.frombuffer(body, dtype="<f4", count=9).reshape(3, 3)  # vertices come first
assert np.allclose(xyz[0], [0.1, -0.2, 0.7]) and np.allclose(xyz[2], [1e-3, 2e-3, 0.5]), xyz
print("ok")
)",
                                          (dir / "c.ply").string());
  EXPECT_EQ(result.out, "ok\n") << result.err;
}

TEST(PointCloud, EmptyCloudIsAValidFile) {
  testing::ScratchDir dir;
  write_pcd({}, dir / "empty.pcd");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  EXPECT_EQ(pcl::io::loadPCDFile((dir / "empty.pcd").string(), cloud), 0);
  EXPECT_EQ(cloud.size(), 0u);
}

}  // namespace
}  // namespace graspscope::render
