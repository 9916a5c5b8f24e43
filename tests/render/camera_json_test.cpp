#include "graspscope/render/camera_json.hpp"

#include <gtest/gtest.h>

#include "graspscope/core/error.hpp"

namespace graspscope::render {
namespace {

RigidTransform tilted_pose() {
  RigidTransform t = look_at({0.1, -0.2, 0.7}, {0.02, 0.01, 0.0});
  t.from_frame = "primesense";
  return t;
}

TEST(CameraJson, TransformRowsRoundTrip) {
  const RigidTransform t = tilted_pose();
  const nlohmann::json rows = transform_json(t);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[3], nlohmann::json({0.0, 0.0, 0.0, 1.0}));
  EXPECT_EQ(rows[0][3].get<double>(), t.translation.x());
  const RigidTransform back =
      transform_from_json(nlohmann::json::parse(rows.dump()), "t.json", "primesense", "world");
  EXPECT_LT((back.rotation - t.rotation).norm(), 1e-15);
  EXPECT_EQ(back.translation, t.translation);
  EXPECT_EQ(back.from_frame, "primesense");
}

TEST(CameraJson, CameraBlockRoundTripsAndNamesItsFrame) {
  CameraIntrinsics k = primesense_intrinsics();
  k.frame = "primesense";
  k.fx = 600.5;
  const nlohmann::json j = camera_json(k, tilted_pose());
  const CameraView back = camera_from_json(nlohmann::json::parse(j.dump()), "grasps.json");
  EXPECT_EQ(back.intrinsics.fx, 600.5);
  EXPECT_EQ(back.intrinsics.width, 640);
  EXPECT_EQ(back.pose.from_frame, "primesense");
  EXPECT_EQ(back.pose.to_frame, "world");
  EXPECT_LT((back.pose.isometry().matrix() - tilted_pose().isometry().matrix()).norm(), 1e-15);
}

TEST(CameraJson, MalformedBlocksAreErrors) {
  nlohmann::json j = camera_json(primesense_intrinsics(), tilted_pose());
  nlohmann::json scaled = j;
  scaled["pose_camera_to_world"][0][0] = 2.0;
  try {
    camera_from_json(scaled, "g.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "g.json: camera.pose_camera_to_world: the rotation is not a proper rotation matrix");
  }
  nlohmann::json short_rows = j;
  short_rows["pose_camera_to_world"].erase(3);
  EXPECT_THROW(camera_from_json(short_rows, "g.json"), Error);
  j.erase("intrinsics");
  EXPECT_THROW(camera_from_json(j, "g.json"), Error);
}

}  // namespace
}  // namespace graspscope::render
