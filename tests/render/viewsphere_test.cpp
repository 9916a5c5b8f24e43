#include "graspscope/render/viewsphere.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "graspscope/core/error.hpp"

namespace graspscope::render {
namespace {

TEST(Viewsphere, ZeroElevationLooksStraightDown) {
  const RigidTransform pose = viewsphere_pose(0.7, 0.0, 0.0, 0.0, 0.0, 0.0, {0.0, 0.0});
  EXPECT_LT((pose.translation - Eigen::Vector3d(0, 0, 0.7)).norm(), 1e-12);
  EXPECT_LT((pose.rotation.col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
}

TEST(Viewsphere, SphericalCoordinatesAndOffsets) {
  const double r = 0.7, elev = 0.3, az = 1.1, roll = 0.5;
  const Eigen::Vector2d object(0.05, -0.02);
  const RigidTransform pose = viewsphere_pose(r, elev, az, roll, 0.03, 0.01, object);
  const Eigen::Vector3d looked_at(0.08, -0.01, 0.0);
  const Eigen::Vector3d expected_eye =
      looked_at + r * Eigen::Vector3d(std::cos(az) * std::sin(elev), std::sin(az) * std::sin(elev),
                                      std::cos(elev));
  EXPECT_LT((pose.translation - expected_eye).norm(), 1e-12);
  // The optical axis passes through the looked-at point at distance r.
  const Eigen::Vector3d in_camera = pose.inverse().apply(looked_at);
  EXPECT_NEAR(in_camera.head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(in_camera.z(), r, 1e-12);
  // Roll turns the image about the optical axis: the angle between the rolled and unrolled x axes.
  const RigidTransform unrolled = viewsphere_pose(r, elev, az, 0.0, 0.03, 0.01, object);
  EXPECT_NEAR(std::acos(unrolled.rotation.col(0).dot(pose.rotation.col(0))), roll, 1e-9);
  EXPECT_NEAR(pose.rotation.determinant(), 1.0, 1e-12);
}

TEST(Viewsphere, SamplesStayInTheirRangesAndRepeatUnderASeed) {
  const ViewsphereRanges ranges;
  RandomStream a(5), b(5);
  for (int i = 0; i < 200; ++i) {
    const ViewSample s = sample_view(ranges, {0.0, 0.0}, a);
    const ViewSample t = sample_view(ranges, {0.0, 0.0}, b);
    EXPECT_EQ(s.camera_pose.translation, t.camera_pose.translation);
    EXPECT_GE(s.radius, 0.65);
    EXPECT_LE(s.radius, 0.75);
    EXPECT_GE(s.elevation, 0.1 * M_PI / 180);
    EXPECT_LE(s.elevation, 5 * M_PI / 180);
    EXPECT_LE(std::abs(s.x), 0.1);
    // The camera looks down at the table.
    EXPECT_LT(s.camera_pose.rotation.col(2).z(), -0.99);
  }
}

TEST(Viewsphere, BadRangesAreErrors) {
  ViewsphereRanges r;
  r.min_radius = 0.8;  // above max
  EXPECT_THROW(r.validate("views"), Error);
  ViewsphereRanges e;
  e.max_elevation = 2.0;
  EXPECT_THROW(e.validate("views"), Error);
}

}  // namespace
}  // namespace graspscope::render
