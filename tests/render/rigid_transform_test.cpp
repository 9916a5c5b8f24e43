#include "graspscope/render/rigid_transform.hpp"

#include <gtest/gtest.h>

#include "graspscope/core/error.hpp"
#include "test_support.hpp"

namespace graspscope::render {
namespace {

using testing::ScratchDir;
using testing::write_text;

TEST(RigidTransform, InverseAndApply) {
  RigidTransform t;
  t.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, -1, 2).normalized()).toRotationMatrix();
  t.translation = Eigen::Vector3d(0.1, 0.2, 0.7);
  const Eigen::Vector3d p(0.3, -0.2, 0.05);
  EXPECT_LT((t.inverse().apply(t.apply(p)) - p).norm(), 1e-15);
  EXPECT_EQ(t.inverse().from_frame, "world");
  EXPECT_LT((t.isometry() * p - t.apply(p)).norm(), 1e-15);
}

TEST(RigidTransform, LookAtPointsTheOpticalAxisAtTheTarget) {
  const Eigen::Vector3d eye(0.3, -0.4, 0.6), target(0.05, 0.02, 0.0);
  const RigidTransform pose = look_at(eye, target);
  EXPECT_LT((pose.rotation * pose.rotation.transpose() - Eigen::Matrix3d::Identity()).norm(),
            1e-12);
  EXPECT_NEAR(pose.rotation.determinant(), 1.0, 1e-12);
  const Eigen::Vector3d in_camera = pose.inverse().apply(target);
  EXPECT_NEAR(in_camera.x(), 0.0, 1e-12);
  EXPECT_NEAR(in_camera.y(), 0.0, 1e-12);
  EXPECT_NEAR(in_camera.z(), (target - eye).norm(), 1e-12);
  EXPECT_LT(pose.rotation.col(1).z(), 0.0);  // image y runs down the world
  // Straight down: image x along world x, image y along world -y.
  const RigidTransform down = look_at({0, 0, 0.7}, Eigen::Vector3d::Zero());
  EXPECT_LT((down.rotation.col(0) - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((down.rotation.col(1) + Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

TEST(RigidTransform, TfFileRoundTripAndAutolabFormat) {
  ScratchDir dir;
  RigidTransform t = look_at({0.2, 0.1, 0.65}, {0, 0, 0});
  t.from_frame = "primesense";
  write_transform(t, dir / "c.tf");
  const std::string text = testing::read_text(dir / "c.tf");
  EXPECT_EQ(text.rfind("primesense\nworld\n", 0), 0u) << text;
  const RigidTransform back = read_transform(dir / "c.tf");
  EXPECT_EQ(back.from_frame, "primesense");
  EXPECT_LT((back.rotation - t.rotation).norm(), 1e-8);
  EXPECT_LT((back.translation - t.translation).norm(), 1e-9);
  // autolab_core writes %f (6 decimals); the rotation is re-orthonormalised on reading.
  write_text(dir / "autolab.tf",
             "camera\nworld\n0.000000 0.000000 0.700000\n1.000000 0.000000 0.000000\n"
             "0.000000 -1.000000 0.000000\n0.000000 0.000000 -1.000000\n");
  const RigidTransform autolab = read_transform(dir / "autolab.tf");
  EXPECT_NEAR(autolab.translation.z(), 0.7, 1e-15);
  EXPECT_NEAR(autolab.rotation(1, 1), -1.0, 1e-15);
}

TEST(RigidTransform, BadTfFilesAreErrors) {
  ScratchDir dir;
  auto expect_bad = [&](const std::string& text, const std::string& reason) {
    write_text(dir / "bad.tf", text);
    testing::expect_file_error([&] { read_transform(dir / "bad.tf"); }, dir / "bad.tf", reason);
  };
  expect_bad("", "frame names");
  expect_bad("camera\nworld\n0 0 0.7\n1 0 0\n0 1 0\n", "number 10");
  expect_bad("camera\nworld\n0 0 nan\n1 0 0\n0 1 0\n0 0 1\n", "number 3");
  expect_bad("camera\nworld\n0 0 0.7\n2 0 0\n0 1 0\n0 0 1\n", "not a proper rotation");
  expect_bad("camera\nworld\n0 0 0.7\n-1 0 0\n0 1 0\n0 0 1\n", "not a proper rotation");
  EXPECT_THROW(read_transform(dir / "missing.tf"), Error);
}

}  // namespace
}  // namespace graspscope::render
