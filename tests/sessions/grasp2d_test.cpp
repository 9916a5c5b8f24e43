#include "graspscope/sessions/grasp2d.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "graspscope/core/error.hpp"
#include "graspscope/sessions/grasp_json.hpp"
#include "graspscope/sessions/gripper.hpp"

namespace graspscope::sessions {
namespace {

constexpr double kPi = std::numbers::pi;

Grasp2D example() {
  Grasp2D g;
  g.center = {300.25, 200.5};
  g.angle = 0.3;
  g.depth = 0.65;
  g.width = 0.05;
  return g;
}

TEST(Grasp2D, WidthInPixelsFollowsK) {
  const auto k = render::primesense_intrinsics();
  EXPECT_NEAR(example().width_px(k), 0.05 * 525 / 0.65, 1e-9);
  const auto [p1, p2] = example().endpoints(k);
  EXPECT_NEAR((p2 - p1).norm(), 0.05 * 525 / 0.65, 1e-9);
  EXPECT_LT(((p1 + p2) / 2 - example().center).norm(), 1e-12);
  EXPECT_NEAR(std::atan2((p2 - p1).y(), (p2 - p1).x()), 0.3, 1e-12);
}

TEST(Grasp2D, FeatureRoundTrip) {
  const auto k = render::primesense_intrinsics();
  const auto v = example().feature(k);
  EXPECT_EQ(v[4], 0.65);
  const Grasp2D back = Grasp2D::from_feature(v, 0.05);
  EXPECT_LT((back.center - example().center).norm(), 1e-12);
  EXPECT_NEAR(back.angle, 0.3, 1e-12);
  EXPECT_EQ(back.depth, 0.65);
  EXPECT_EQ(back.width, 0.05);
}

TEST(Grasp2D, HandPoseRowMatchesDexNetColumns) {
  const auto k = render::primesense_intrinsics();
  Grasp2D g = example();
  g.angle = -0.5;  // stored in [0, 2 pi)
  const auto row = g.hand_pose(k);
  EXPECT_EQ(row[0], 200.5);   // row
  EXPECT_EQ(row[1], 300.25);  // column
  EXPECT_EQ(row[2], 0.65);    // depth
  EXPECT_NEAR(row[3], 2 * kPi - 0.5, 1e-12);
  EXPECT_EQ(row[4], 200.5 - 239.5);   // row - cy
  EXPECT_EQ(row[5], 300.25 - 319.5);  // col - cx
  EXPECT_NEAR(row[6], 0.05 * 525 / 0.65, 1e-9);
  const Grasp2D back = Grasp2D::from_hand_pose(row, k);
  EXPECT_LT((back.center - g.center).norm(), 1e-12);
  EXPECT_NEAR(back.width, 0.05, 1e-12);
  EXPECT_NEAR(std::cos(back.angle), std::cos(g.angle), 1e-12);
}

TEST(Grasp2D, PoseApproachesAlongTheOpticalAxis) {
  const auto k = render::primesense_intrinsics();
  const Grasp2D g = example();
  const auto pose = g.pose_in_camera(k);
  EXPECT_LT((pose.translation - k.deproject(g.center, g.depth)).norm(), 1e-12);
  EXPECT_LT((pose.rotation.col(0) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_LT((pose.rotation.col(1) - Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0)).norm(),
            1e-12);
  EXPECT_NEAR(pose.rotation.determinant(), 1.0, 1e-12);
  // Seen by a top-down camera 0.7 m up, the grasp approaches straight down onto the table.
  const auto camera = render::look_at({0, 0, 0.7}, Eigen::Vector3d::Zero());
  const auto world = g.pose_in_world(k, camera);
  EXPECT_LT((world.rotation.col(0) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_NEAR(world.translation.z(), 0.7 - 0.65, 1e-12);
  EXPECT_EQ(world.to_frame, "world");
}

TEST(GraspJson, RoundTripAndErrors) {
  const auto k = render::primesense_intrinsics();
  Grasp2D with_contacts = example();
  with_contacts.contacts =
      std::array<Eigen::Vector2d, 2>{Eigen::Vector2d(290, 195), Eigen::Vector2d(310, 206)};
  const auto j = grasps_to_json({example(), with_contacts}, k);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[1]["id"], 1);
  EXPECT_TRUE(j[0]["contacts"].is_null());
  EXPECT_NEAR(j[0]["width_px"].get<double>(), 0.05 * 525 / 0.65, 1e-9);
  const auto back = grasps_from_json(nlohmann::json::parse(j.dump()), "g.json");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].center, example().center);
  EXPECT_FALSE(back[0].contacts.has_value());
  EXPECT_EQ((*back[1].contacts)[1], Eigen::Vector2d(310, 206));
  auto bad = j;
  bad[1]["depth"] = "deep";
  try {
    grasps_from_json(bad, "g.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "g.json: grasps[1].depth: must be a finite number");
  }
  bad = j;
  bad[0]["center"] = {1};
  EXPECT_THROW(grasps_from_json(bad, "g.json"), Error);
  EXPECT_THROW(grasps_from_json(nlohmann::json::object(), "g.json"), Error);
}

TEST(Gripper, DefaultsAreYumiLikeAndValidated) {
  Gripper gripper;
  EXPECT_EQ(gripper.max_opening, 0.05);
  EXPECT_EQ(gripper.jaw_width, 0.005);
  gripper.validate("session");
  gripper.jaw_depth = -1;
  EXPECT_THROW(gripper.validate("session"), Error);
}

}  // namespace
}  // namespace graspscope::sessions
