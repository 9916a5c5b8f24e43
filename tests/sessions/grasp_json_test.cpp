#include "graspscope/sessions/grasp_json.hpp"

#include <gtest/gtest.h>

#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/render/scene.hpp"
#include "test_support.hpp"

namespace graspscope::sessions {
namespace {

GraspFile example_file() {
  GraspFile f;
  Grasp2D a, b;
  a.center = {300.25, 200.5};
  a.angle = 0.3;
  a.depth = 0.65;
  a.width = 0.04;
  a.contacts = std::array<Eigen::Vector2d, 2>{Eigen::Vector2d(290, 195), Eigen::Vector2d(310, 206)};
  b.center = {100, 50};
  b.angle = -1.2;
  b.depth = 0.7;
  b.width = 0.03;
  f.grasps = {a, b};
  f.ids = {7, 3};
  f.intrinsics = render::primesense_intrinsics();
  f.camera_pose = render::top_down_camera(0.7);
  f.gripper.max_opening = 0.085;
  f.gripper.jaw_depth = 0.04;
  f.collision_check = "occupancy";
  f.in_collision = {true, false};
  f.diagnostics = {{"edge_pixels", 12}, {"summary", "12 edge pixels"}};
  return f;
}

TEST(GraspFile, WrittenAndReadBackAsItWas) {
  const testing::ScratchDir dir;
  const GraspFile f = example_file();
  write_grasps_file(f, dir / "grasps.json");
  const GraspFile back = read_grasps_file(dir / "grasps.json");
  ASSERT_EQ(back.grasps.size(), 2u);
  EXPECT_EQ(back.ids, f.ids);
  EXPECT_EQ(back.grasps[0].center, f.grasps[0].center);
  EXPECT_EQ(back.grasps[1].angle, f.grasps[1].angle);
  EXPECT_EQ(back.grasps[1].width, f.grasps[1].width);
  EXPECT_EQ((*back.grasps[0].contacts)[1], (*f.grasps[0].contacts)[1]);
  EXPECT_FALSE(back.grasps[1].contacts.has_value());
  EXPECT_EQ(back.intrinsics.fx, f.intrinsics.fx);
  EXPECT_EQ(back.camera_pose.translation, f.camera_pose.translation);
  EXPECT_EQ(back.gripper.max_opening, 0.085);
  EXPECT_EQ(back.gripper.jaw_depth, 0.04);
  EXPECT_EQ(back.gripper.jaw_width, Gripper().jaw_width);
  EXPECT_EQ(back.collision_check, "occupancy");
  EXPECT_EQ(back.in_collision, f.in_collision);
  EXPECT_EQ(back.diagnostics, f.diagnostics);
  // The jaw tips are written for readers that draw, at the grasp's width in pixels.
  const nlohmann::json j = read_json_file(dir / "grasps.json");
  const auto [p1, p2] = f.grasps[0].endpoints(f.intrinsics);
  EXPECT_EQ(j["grasps"][0]["jaws"], nlohmann::json({{p1.x(), p1.y()}, {p2.x(), p2.y()}}));
  EXPECT_EQ(j["grasps"][1]["id"], 3);
}

TEST(GraspFile, CollisionsForSomeGraspsOnlyAreAnError) {
  const testing::ScratchDir dir;
  nlohmann::json j = grasp_file_json(example_file());
  j["grasps"][1].erase("collision");
  write_json_file(dir / "g.json", j);
  testing::expect_file_error([&] { read_grasps_file(dir / "g.json"); }, dir / "g.json",
                             "collision is given for some grasps, not all");
}

TEST(GripperJson, RoundTripKeepsDefaultsForMissingKeys) {
  Gripper g;
  g.max_opening = 0.1;
  g.jaw_length = 0.025;
  EXPECT_EQ(gripper_from_json(gripper_json(g), "f").jaw_length, 0.025);
  const Gripper partial = gripper_from_json({{"max_opening", 0.07}}, "f");
  EXPECT_EQ(partial.max_opening, 0.07);
  EXPECT_EQ(partial.jaw_depth, Gripper().jaw_depth);
  EXPECT_THROW(gripper_from_json({{"max_opening", -1}}, "f"), Error);
  EXPECT_THROW(gripper_from_json({{"jaw_width", "wide"}}, "f"), Error);
}

}  // namespace
}  // namespace graspscope::sessions
