#include "graspscope/sessions/grasp_collision.hpp"

#include <gtest/gtest.h>

#include "graspscope/render/point_cloud.hpp"
#include "graspscope/render/primitives.hpp"
#include "graspscope/render/renderer.hpp"

namespace graspscope::sessions {
namespace {

// A 0.03 x 0.06 x 0.04 m box at the origin on the table, seen from 0.7 m straight down; its top
// is at depth 0.66 m, the table at 0.7 m.
struct BoxScene {
  render::Scene scene;
  render::OccupancyMap occupancy;
  BoxScene() : scene(make_scene()), occupancy(build_occupancy(scene)) {}

  static render::Scene make_scene() {
    render::Scene s;
    s.intrinsics = render::primesense_intrinsics();
    s.camera_pose = render::top_down_camera(0.7);
    render::SceneObject box;
    box.mesh = std::make_shared<const render::TriangleMesh>(render::make_box({0.03, 0.06, 0.04}));
    box.pose.translation() = Eigen::Vector3d(0, 0, 0.02);
    s.objects.push_back(box);
    return s;
  }
  static render::OccupancyMap build_occupancy(const render::Scene& s) {
    static std::unique_ptr<render::Renderer> renderer = render::make_renderer();
    const render::Frame frame = renderer->render(s);
    const auto points =
        render::transform_points(render::deproject_depth(frame.depth, s.intrinsics), s.camera_pose);
    return render::OccupancyMap(points, s.camera_pose.translation.cast<float>(), 0.0025);
  }
};

// A grasp at the box centre, jaws along world x (image x), opening `width`, tips at `depth`.
Grasp2D across_the_box(double width, double depth) {
  Grasp2D g;
  g.center = {319.5, 239.5};
  g.angle = 0.0;
  g.width = width;
  g.depth = depth;
  return g;
}

void expect_both(const BoxScene& s, const Grasp2D& g, bool collides, const char* what) {
  const Gripper gripper;
  const CollisionResult mesh = check_collision(g, s.scene, gripper);
  const CollisionResult occupancy =
      check_collision(g, s.scene.intrinsics, s.scene.camera_pose, gripper, s.occupancy);
  EXPECT_EQ(mesh.in_collision, collides) << what << " (mesh)";
  EXPECT_EQ(occupancy.in_collision, collides) << what << " (occupancy)";
  EXPECT_EQ(mesh.check, CollisionCheck::kMesh);
  EXPECT_EQ(occupancy.check, CollisionCheck::kOccupancy);
  EXPECT_STREQ(collision_check_name(occupancy.check), "occupancy");
}

TEST(GraspCollision, JawsClearAnObjectNarrowerThanTheOpening) {
  const BoxScene s;
  expect_both(s, across_the_box(0.05, 0.68), false, "0.05 m opening over a 0.03 m box");
  expect_both(s, across_the_box(0.02, 0.68), true, "0.02 m opening lands on the box top");
  expect_both(s, across_the_box(0.05, 0.71), true, "tips below the table");
  // The jaws reach 0.03 m below the palm: tips 0.035 m below the top bring the palm onto it.
  expect_both(s, across_the_box(0.05, 0.695), true, "palm on the box top");
  expect_both(s, across_the_box(0.05, 0.685), false, "palm 5 mm above the box top");
  // Along the box's 0.06 m side the 0.05 m jaws land on it.
  Grasp2D along = across_the_box(0.05, 0.68);
  along.angle = M_PI / 2;
  expect_both(s, along, true, "jaws across the long side");
}

TEST(GraspCollision, SweptJawsSpanCameraToTips) {
  const BoxScene s;
  const auto jaws =
      swept_jaws(across_the_box(0.05, 0.68), s.scene.intrinsics, s.scene.camera_pose, Gripper{});
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(jaws[j].half_extents.x(), 0.34, 1e-12);  // half of 0.68 m along the approach
    EXPECT_NEAR(jaws[j].pose.translation().z(), 0.7 - 0.34, 1e-12);
    EXPECT_NEAR(std::abs(jaws[j].pose.translation().x()), 0.025 + 0.0025, 1e-12);  // inner face
  }
  // The palm: from the camera down to 0.65 m, the jaw tips' depth less the 0.03 m jaws.
  EXPECT_NEAR(jaws[2].half_extents.x(), 0.325, 1e-12);
  EXPECT_NEAR(jaws[2].pose.translation().z(), 0.7 - 0.325, 1e-12);
  EXPECT_NEAR(jaws[2].half_extents.y(), 0.025 + 0.005, 1e-12);
}

TEST(GraspCollision, TriangleBoxSeparatingAxes) {
  JawBox box;
  box.half_extents = Eigen::Vector3d(1, 1, 1);
  EXPECT_TRUE(triangle_intersects_box({0, 0, 0}, {3, 0, 0}, {0, 3, 0}, box));     // a corner inside
  EXPECT_TRUE(triangle_intersects_box({-5, -5, 0}, {5, -5, 0}, {0, 5, 0}, box));  // spans it
  EXPECT_FALSE(triangle_intersects_box({2, 2, 2}, {3, 2, 2}, {2, 3, 2}, box));    // beside it
  // Near a corner but cut off by the triangle's plane (x + y + z = 3.1 > 3).
  EXPECT_FALSE(triangle_intersects_box({3.1, 0, 0}, {0, 3.1, 0}, {0, 0, 3.1}, box));
  EXPECT_TRUE(triangle_intersects_box({2.9, 0, 0}, {0, 2.9, 0}, {0, 0, 2.9}, box));
  // A vertical sliver in the plane x + y = 1.6 cuts the box's corner region.
  EXPECT_TRUE(triangle_intersects_box({1.6, 0, -5}, {0, 1.6, -5}, {0.8, 0.8, 5}, box));
}

}  // namespace
}  // namespace graspscope::sessions
