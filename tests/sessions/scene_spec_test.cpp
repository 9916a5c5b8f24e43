#include "graspscope/sessions/scene_spec.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "graspscope/core/error.hpp"
#include "graspscope/render/primitives.hpp"
#include "test_support.hpp"

namespace graspscope::sessions {
namespace {

using testing::ScratchDir;
using testing::write_text;

TEST(SceneSpec, PlacesObjectsOnTheTableInTheirStablePose) {
  ScratchDir dir;
  render::write_mesh(render::make_box({0.03, 0.045, 0.06}), dir / "box.stl");
  write_text(dir / "scene.yaml",
             "scene:\n  camera: {height: 0.6}\n  objects:\n"
             "    - {mesh: box.stl, stable_pose: 4, rotation_deg: 90, offset: [0.1, -0.05]}\n"
             "    - {name: second, mesh: box.stl}\n");
  const SceneSpec spec = read_scene_file(dir / "scene.yaml");
  ASSERT_EQ(spec.objects.size(), 2u);
  EXPECT_NEAR(spec.objects[0].rotation, std::numbers::pi / 2, 1e-15);
  const BuiltScene built = build_scene(spec);
  ASSERT_EQ(built.scene.objects.size(), 2u);
  EXPECT_EQ(built.objects[0].name, "box");
  EXPECT_EQ(built.objects[1].name, "second");
  EXPECT_EQ(built.scene.objects[0].id, 1);
  EXPECT_EQ(built.scene.objects[1].id, 2);
  EXPECT_NEAR(built.scene.camera_pose.translation.z(), 0.6, 1e-15);
  // Pose 4 rests on a 0.03 x 0.045 face (normal along z): the box stands 0.06 tall.
  const auto placed =
      render::transformed(*built.scene.objects[0].mesh, built.scene.objects[0].pose);
  const auto box = render::bounding_box(placed);
  EXPECT_NEAR(box.min().z(), 0.0, 1e-8);
  EXPECT_NEAR(box.max().z(), 0.06, 1e-8);  // STL stores float32
  const Eigen::Vector3d com = built.scene.objects[0].pose * built.objects[0].mass.center_of_mass;
  EXPECT_NEAR(com.x(), 0.1, 1e-8);
  EXPECT_NEAR(com.y(), -0.05, 1e-8);
  // Pose 0 rests on the largest face: 0.03 tall.
  const auto first = render::bounding_box(
      render::transformed(*built.scene.objects[1].mesh, built.scene.objects[1].pose));
  EXPECT_NEAR(first.max().z(), 0.03, 1e-8);
}

// as_modelled: the mesh keeps its orientation, its lowest point on the table and its centre of
// mass above its offset; a sphere so placed has no round-object warning (its stable poses, none
// of which holds, are not computed).
TEST(SceneSpec, AsModelledKeepsTheMeshOrientation) {
  ScratchDir dir;
  Eigen::Isometry3d tilted = Eigen::Isometry3d::Identity();
  tilted.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  tilted.translation() << 0.2, -0.4, 0.7;
  const render::TriangleMesh box =
      render::transformed(render::make_box({0.03, 0.045, 0.06}), tilted);
  render::write_mesh(box, dir / "box.ply");
  render::write_mesh(render::make_sphere(0.04, 4), dir / "ball.ply");
  write_text(dir / "scene.yaml",
             "scene:\n  objects:\n"
             "    - {mesh: box.ply, as_modelled: true, offset: [0.1, -0.05]}\n"
             "    - {mesh: ball.ply, as_modelled: true}\n"
             "    - {mesh: ball.ply}\n");
  const BuiltScene built = build_scene(read_scene_file(dir / "scene.yaml"));
  const Eigen::Isometry3d& pose = built.scene.objects[0].pose;
  EXPECT_TRUE(pose.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-15));
  const render::TriangleMesh& loaded = *built.scene.objects[0].mesh;  // PLY: float32 coordinates
  const auto placed = render::bounding_box(render::transformed(loaded, pose));
  EXPECT_NEAR(placed.min().z(), 0.0, 1e-12);
  EXPECT_NEAR(placed.max().z() - placed.min().z(),
              render::bounding_box(box).max().z() - render::bounding_box(box).min().z(), 1e-7);
  const Eigen::Vector3d com = pose * built.objects[0].mass.center_of_mass;
  EXPECT_NEAR(com.x(), 0.1, 1e-12);
  EXPECT_NEAR(com.y(), -0.05, 1e-12);
  EXPECT_TRUE(built.objects[0].as_modelled);
  ASSERT_EQ(built.objects[0].stable_poses.size(), 1u);
  EXPECT_EQ(built.objects[0].stable_poses[0].probability, 1.0);
  auto round_warning = [&](std::size_t i) {
    for (const std::string& w : built.objects[i].warnings)
      if (w.find("no stable pose has p >= 0.01") != std::string::npos) return true;
    return false;
  };
  EXPECT_FALSE(round_warning(1));
  EXPECT_TRUE(round_warning(2));  // the same sphere in a stable pose
}

void expect_bad_yaml(const std::string& text, const std::string& fragment) {
  ScratchDir dir;
  render::write_mesh(render::make_box({0.03, 0.045, 0.06}), dir / "box.stl");
  write_text(dir / "scene.yaml", text);
  try {
    build_scene(read_scene_file(dir / "scene.yaml"));
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
  }
}

TEST(SceneSpec, BadFilesNameTheFileLineAndKey) {
  expect_bad_yaml("scene: [unclosed\n", "invalid YAML");
  expect_bad_yaml("other: 1\n", "missing: the file needs a 'scene:' section");
  expect_bad_yaml("scene:\n  objects:\n    - {mesh: box.stl, colour: red}\n",
                  "scene.yaml:3: scene.objects[0].colour: unknown key");
  expect_bad_yaml("scene:\n  objects:\n    - {mesh: box.stl, scale: big}\n",
                  "scene.objects[0].scale: expected a number > 0, found 'big'");
  expect_bad_yaml("scene:\n  objects:\n    - {mesh: box.stl, offset: [1]}\n",
                  "scene.objects[0].offset: expected a list of 2 numbers");
  expect_bad_yaml("scene:\n  objects: []\n",
                  "scene.objects: expected a list of at least one object");
  expect_bad_yaml(
      "scene:\n  camera: {height: -1}\n  objects:\n    - {mesh: box.stl}\n",
      "scene.camera.height: '-1' is out of range: expected a number of metres in (0, 100]");
  expect_bad_yaml("scene:\n  objects:\n    - {mesh: missing.stl}\n", "missing.stl: no such file");
  expect_bad_yaml("scene:\n  objects:\n    - {mesh: box.stl, stable_pose: 6}\n",
                  "scene.yaml:3: scene.objects[0].stable_pose: stable pose 6 does not exist");
  expect_bad_yaml("scene:\n  objects:\n    - {mesh: box.stl, stable_pose: 1, as_modelled: true}\n",
                  "scene.objects[0].stable_pose: stable pose 1 given with as_modelled");
  expect_bad_yaml(
      "scene:\n  objects:\n    - mesh: box.stl\n      scale:\n        a: 1\n        b: 2\n",
      "scene.objects[0].scale: expected a number > 0, found a mapping");
  expect_bad_yaml("scene:\n  objects:\n    - {mesh: box.stl}\n  [1, 2]: 3\n",
                  "keys must be plain names");
}

}  // namespace
}  // namespace graspscope::sessions
