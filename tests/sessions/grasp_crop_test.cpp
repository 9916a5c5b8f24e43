#include "graspscope/sessions/grasp_crop.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "graspscope/render/primitives.hpp"
#include "graspscope/render/renderer.hpp"

namespace graspscope::sessions {
namespace {

// An L-shaped block (no symmetry) on the table, turned by yaw about the optical axis of a
// top-down camera: the image turns about the principal point by the same angle.
cv::Mat render_l(double yaw) {
  static std::unique_ptr<render::Renderer> renderer = render::make_renderer();
  render::Scene scene;
  scene.intrinsics = render::primesense_intrinsics();
  scene.camera_pose = render::top_down_camera(0.7);
  render::SceneObject l_shape;
  l_shape.mesh =
      std::make_shared<const render::TriangleMesh>(render::make_l_shape(0.06, 0.045, 0.015, 0.03));
  l_shape.pose.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  l_shape.pose.translate(Eigen::Vector3d(0.004, 0.003, 0.015));
  scene.objects.push_back(l_shape);
  return renderer->render(scene).depth;
}

Grasp2D at_principal_point(double angle) {
  Grasp2D g;
  g.center = {319.5, 239.5};
  g.angle = angle;
  g.depth = 0.68;
  return g;
}

TEST(GraspCrop, CropOfAGraspAtAngleTEqualsCropAtZeroOfTheSceneTurnedByT) {
  const double t = 0.6;
  // Image y points along world -y, so a world yaw of +t turns image directions by -t: the scene
  // turned by +t shows along angle 0 what the original shows along angle t.
  const GraspCrop turned_grasp = crop_grasp(render_l(0.0), at_principal_point(t));
  const GraspCrop turned_scene = crop_grasp(render_l(t), at_principal_point(0.0));
  ASSERT_EQ(turned_grasp.depth.size(), cv::Size(32, 32));
  cv::Mat difference;
  cv::absdiff(turned_grasp.depth, turned_scene.depth, difference);
  int large = 0;
  for (int r = 0; r < 32; ++r) {
    for (int c = 0; c < 32; ++c) large += difference.at<float>(r, c) > 0.005f;
  }
  // Only pixels on the outline differ (they are sampled at different sub-pixel positions).
  EXPECT_LT(large, 32 * 32 / 20) << large << " of 1024 pixels differ by more than 5 mm";
  EXPECT_LT(cv::mean(difference)[0], 1e-3);
  // The crop is not trivially constant: it holds both the block and the table.
  double lo, hi;
  cv::minMaxLoc(turned_grasp.depth, &lo, &hi);
  EXPECT_NEAR(lo, 0.67, 1e-3);
  EXPECT_NEAR(hi, 0.7, 1e-3);
}

TEST(GraspCrop, TransformMapsCropPixelsBackToTheImage) {
  cv::Mat depth(480, 640, CV_32FC1);
  for (int r = 0; r < 480; ++r) {
    for (int c = 0; c < 640; ++c)
      depth.at<float>(r, c) = 0.5f + 0.001f * c + 0.0005f * r;  // a plane
  }
  Grasp2D g = at_principal_point(0.9);
  g.center = {250.3, 170.8};
  for (CropMode mode : {CropMode::kDataset, CropMode::kPolicy}) {
    CropOptions o;
    o.mode = mode;
    const GraspCrop crop = crop_grasp(depth, g, o);
    // The crop centre is the grasp centre, the crop's +x is the jaw axis, 3 image pixels a step
    // (the policy's 640 / 3 image is 213 pixels wide, so its step is 640 / 213 along x).
    const Eigen::Vector2d centre = crop.transform.to_image({15.5, 15.5});
    EXPECT_LT((centre - g.center).norm(), 1e-9);
    const Eigen::Vector2d step = crop.transform.to_image({16.5, 15.5}) - centre;
    const Eigen::Vector2d expected_step =
        mode == CropMode::kDataset
            ? Eigen::Vector2d(3.0 * g.axis())
            : Eigen::Vector2d(640.0 / 213 * g.axis().x(), 3.0 * g.axis().y());
    EXPECT_LT((step - expected_step).norm(), 1e-9);
    // Crop +y is the jaw axis turned a quarter towards image +y (no mirror).
    const Eigen::Vector2d down = crop.transform.to_image({15.5, 16.5}) - centre;
    const Eigen::Vector2d across(-g.axis().y(), g.axis().x());
    EXPECT_GT(down.normalized().dot(across), 1 - 1e-4);  // the policy scales x and y a little apart
    EXPECT_LT(
        (crop.transform.to_crop(crop.transform.to_image({3.0, 29.0})) - Eigen::Vector2d(3, 29))
            .norm(),
        1e-9);
    // On a plane, bilinear interpolation is exact: each crop value is the plane at its image point,
    // up to OpenCV's 1/32-pixel interpolation weights (0.0011 m per pixel / 32 here).
    for (const auto& [u, v] : {std::pair{0, 0}, {31, 0}, {10, 20}, {31, 31}}) {
      const Eigen::Vector2d p = crop.transform.to_image({u, v});
      EXPECT_NEAR(crop.depth.at<float>(v, u), 0.5 + 0.001 * p.x() + 0.0005 * p.y(), 5e-5)
          << u << "," << v;
    }
  }
}

TEST(GraspCrop, MasksAreCroppedNearestAndOutsideIsZero) {
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.7));
  cv::Mat mask(480, 640, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(300, 220, 40, 40)).setTo(3);
  const GraspCrop crop = crop_grasp(depth, at_principal_point(0.0), {}, mask);
  ASSERT_EQ(crop.mask.type(), CV_8UC1);
  std::set<int> values;
  for (int r = 0; r < 32; ++r) {
    for (int c = 0; c < 32; ++c) values.insert(crop.mask.at<std::uint8_t>(r, c));
  }
  EXPECT_EQ(values, (std::set<int>{0, 3}));  // nearest: no blended values
  Grasp2D corner = at_principal_point(0.0);
  corner.center = {2, 2};
  const GraspCrop outside = crop_grasp(depth, corner);
  EXPECT_EQ(outside.depth.at<float>(0, 0), 0.0f);
  EXPECT_NEAR(outside.depth.at<float>(31, 31), 0.7f, 1e-6);
}

}  // namespace
}  // namespace graspscope::sessions
