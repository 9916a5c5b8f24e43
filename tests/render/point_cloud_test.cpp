#include "graspscope/render/point_cloud.hpp"

#include <gtest/gtest.h>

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

TEST(PointCloud, PcdAndPlyFilesRoundTrip) {
  testing::ScratchDir dir;
  const std::vector<Eigen::Vector3f> points = {
      {0.1f, -0.2f, 0.7f}, {0.0f, 0.0f, 0.65f}, {1e-3f, 2e-3f, 0.5f}};
  RigidTransform t = look_at({0, 0, 0.7}, {0, 0, 0});
  const auto world = transform_points(points, t);
  EXPECT_NEAR(world[1].z(), 0.05f, 1e-6);  // 0.65 below a camera at 0.7
  write_pcd(points, dir / "c.pcd");
  const auto back = read_pcd(dir / "c.pcd");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[0], points[0]);
  write_ply(points, dir / "c.ply");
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

TEST(PointCloud, BadPcdIsAnError) {
  testing::ScratchDir dir;
  testing::write_text(dir / "bad.pcd", "not a pcd");
  EXPECT_THROW(read_pcd(dir / "bad.pcd"), Error);
  EXPECT_THROW(read_pcd(dir / "missing.pcd"), Error);
}

}  // namespace
}  // namespace graspscope::render
