#include "graspscope/render/renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "graspscope/render/primitives.hpp"

namespace graspscope::render {
namespace {

// One renderer (one GL context) for the whole suite.
Renderer& renderer() {
  static std::unique_ptr<Renderer> instance = make_renderer();
  return *instance;
}

SceneObject object(TriangleMesh mesh, const Eigen::Vector3d& position, std::uint16_t id) {
  SceneObject o;
  o.mesh = std::make_shared<const TriangleMesh>(std::move(mesh));
  o.pose.translation() = position;
  o.id = id;
  return o;
}

// The pixels of one object id: how many, and their centroid (x, y).
struct Blob {
  int count = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
};

Blob mask_blob(const cv::Mat& mask, std::uint16_t id) {
  Blob blob;
  for (int r = 0; r < mask.rows; ++r) {
    for (int c = 0; c < mask.cols; ++c) {
      if (mask.at<std::uint16_t>(r, c) != id) continue;
      blob.centroid += Eigen::Vector2d(c, r);
      ++blob.count;
    }
  }
  if (blob.count > 0) blob.centroid /= blob.count;
  return blob;
}

Scene top_down_scene(double height) {
  Scene scene;
  scene.intrinsics = primesense_intrinsics();
  scene.camera_pose = top_down_camera(height);
  return scene;
}

TEST(Renderer, DescribesItsBackEnd) {
  EXPECT_EQ(renderer().description().rfind("OSMesa, ", 0), 0u) << renderer().description();
}

TEST(Renderer, TablePlaneIsExactAtEveryPixel) {
  const Frame frame = renderer().render(top_down_scene(0.7));
  ASSERT_EQ(frame.depth.type(), CV_32FC1);
  ASSERT_EQ(frame.depth.rows, 480);
  ASSERT_EQ(frame.depth.cols, 640);
  double worst = 0;
  for (int r = 0; r < frame.depth.rows; ++r) {
    for (int c = 0; c < frame.depth.cols; ++c)
      worst = std::max(worst, std::abs(frame.depth.at<float>(r, c) - 0.7));
  }
  EXPECT_LT(worst, 0.5e-3);
  EXPECT_LT(worst, 1e-6) << "depth comes from camera-frame z, not the z-buffer";
}

TEST(Renderer, TiltedPlaneMatchesRayIntersection) {
  Scene scene = top_down_scene(0.7);
  scene.camera_pose = look_at({0.25, -0.3, 0.55}, {0.02, 0.03, 0.0});
  const Frame frame = renderer().render(scene);
  const CameraIntrinsics& k = scene.intrinsics;
  const Eigen::Matrix3d R = scene.camera_pose.rotation;
  const Eigen::Vector3d eye = scene.camera_pose.translation;
  double worst = 0;
  int hits = 0;
  for (int r = 0; r < k.height; ++r) {
    for (int c = 0; c < k.width; ++c) {
      // The ray through pixel (c, r) with unit camera z meets z_world = 0 at depth t.
      const Eigen::Vector3d ray = k.deproject(Eigen::Vector2d(c, r), 1.0);
      const double t = -eye.z() / (R * ray).z();
      const float d = frame.depth.at<float>(r, c);
      if (d > 0) {
        ++hits;
        worst = std::max(worst, std::abs(d - t));
      }
    }
  }
  EXPECT_EQ(hits, k.width * k.height);
  EXPECT_LT(worst, 0.5e-3);
}

TEST(Renderer, BoxTopDepthAndFootprint) {
  Scene scene = top_down_scene(0.7);
  const Eigen::Vector3d size(0.06, 0.04, 0.05);
  scene.objects.push_back(object(make_box(size), {0.03, -0.02, size.z() / 2}, 3));
  const Frame frame = renderer().render(scene);
  const CameraIntrinsics& k = scene.intrinsics;
  const Eigen::Isometry3d world_to_camera = scene.camera_pose.isometry().inverse();
  // The top face at height 0.05 lies at depth 0.65; its corners project through K.
  const Eigen::Vector3d corner_a = world_to_camera * Eigen::Vector3d(0.0, -0.04, 0.05);
  const Eigen::Vector3d corner_b = world_to_camera * Eigen::Vector3d(0.06, 0.0, 0.05);
  const Eigen::Vector2d pa = k.project(corner_a), pb = k.project(corner_b);
  const double x0 = std::min(pa.x(), pb.x()), x1 = std::max(pa.x(), pb.x());
  const double y0 = std::min(pa.y(), pb.y()), y1 = std::max(pa.y(), pb.y());
  int inside = 0;
  for (int r = 0; r < k.height; ++r) {
    for (int c = 0; c < k.width; ++c) {
      const bool in_top = c > x0 + 0.5 && c < x1 - 0.5 && r > y0 + 0.5 && r < y1 - 0.5;
      const bool outside_box = c < x0 - 0.5 || c > x1 + 0.5 || r < y0 - 0.5 || r > y1 + 0.5;
      const float d = frame.depth.at<float>(r, c);
      const auto id = frame.mask.at<std::uint16_t>(r, c);
      if (in_top) {
        ++inside;
        EXPECT_NEAR(d, 0.65, 0.5e-3) << r << "," << c;
        EXPECT_EQ(id, 3);
      }
      // The top is the nearest face, so nothing of the box shows beyond its top's outline.
      if (outside_box) {
        EXPECT_EQ(id, 0);
        EXPECT_NEAR(d, 0.7, 0.5e-3);
      }
    }
  }
  EXPECT_GT(inside, 1400);  // about 47 x 31 pixels
}

TEST(Renderer, PointsLandOnThePixelsKPredicts) {
  // A thin square plate parallel to the image plane: its image is a square whose pixel centroid
  // is the projection of the plate's centre.
  Scene scene = top_down_scene(0.7);
  scene.table.enabled = false;
  const Eigen::Vector3d centre(0.0731, 0.0412, 0.1);
  scene.objects.push_back(object(make_box({0.02, 0.02, 0.001}), centre, 1));
  const Blob blob = mask_blob(renderer().render(scene).mask, 1);
  ASSERT_GT(blob.count, 100);
  const Eigen::Vector3d top_centre =
      scene.camera_pose.isometry().inverse() * (centre + Eigen::Vector3d(0, 0, 0.0005));
  const Eigen::Vector2d expected = scene.intrinsics.project(top_centre);
  EXPECT_LT((blob.centroid - expected).norm(), 0.5);
  // And the projection agrees with the analytic pinhole for this camera.
  EXPECT_NEAR(expected.x(), 319.5 + 525 * 0.0731 / 0.5995, 1e-9);
}

TEST(Renderer, SkewedAndOffCentreIntrinsics) {
  Scene scene = top_down_scene(0.6);
  scene.table.enabled = false;
  scene.intrinsics.width = 320;
  scene.intrinsics.height = 240;
  scene.intrinsics.fx = 300;
  scene.intrinsics.fy = 280;
  scene.intrinsics.cx = 150.25;
  scene.intrinsics.cy = 130.75;
  scene.intrinsics.skew = 20;
  const Eigen::Vector3d centre(-0.03, 0.02, 0.05);
  scene.objects.push_back(object(make_box({0.02, 0.02, 0.001}), centre, 1));
  // The image of the square is a parallelogram (skew); its centroid is still the centre's image.
  const Blob blob = mask_blob(renderer().render(scene).mask, 1);
  ASSERT_GT(blob.count, 50);
  const Eigen::Vector2d expected = scene.intrinsics.project(
      scene.camera_pose.isometry().inverse() * (centre + Eigen::Vector3d(0, 0, 0.0005)));
  EXPECT_LT((blob.centroid - expected).norm(), 0.5);
}

TEST(Renderer, WithoutTableBackgroundHasNoReturn) {
  Scene scene = top_down_scene(0.7);
  scene.objects.push_back(object(make_sphere(0.03, 3), {0, 0, 0.03}, 1));
  RenderRequest request;
  request.table = false;
  const Frame frame = renderer().render(scene, request);
  EXPECT_EQ(frame.depth.at<float>(0, 0), 0.0f);
  EXPECT_EQ(frame.mask.at<std::uint16_t>(0, 0), 0);
  EXPECT_NEAR(frame.depth.at<float>(239, 319), 0.7 - 0.06, 1e-3);  // near the sphere's top
  // The colour image shows the object brighter than the empty background.
  const cv::Vec3b centre = frame.color.at<cv::Vec3b>(240, 320),
                  corner = frame.color.at<cv::Vec3b>(0, 0);
  EXPECT_GT(centre[0] + centre[1] + centre[2], corner[0] + corner[1] + corner[2] + 100);
}

TEST(Renderer, NearerObjectsOccludeAndKeepTheirIds) {
  Scene scene = top_down_scene(0.7);
  scene.objects.push_back(object(make_box({0.1, 0.1, 0.02}), {0, 0, 0.01}, 1));
  scene.objects.push_back(object(make_box({0.02, 0.02, 0.02}), {0, 0, 0.03}, 2));
  const Frame frame = renderer().render(scene);
  EXPECT_EQ(frame.mask.at<std::uint16_t>(240, 320), 2);
  EXPECT_NEAR(frame.depth.at<float>(240, 320), 0.66, 0.5e-3);
  EXPECT_EQ(frame.mask.at<std::uint16_t>(240, 350), 1);  // 0.039 m off centre, on the wide box
  EXPECT_NEAR(frame.depth.at<float>(240, 350), 0.68, 0.5e-3);
}

TEST(Renderer, RequestLeavesOutWhatIsNotAskedFor) {
  RenderRequest depth_only;
  depth_only.color = false;
  depth_only.mask = false;
  const Frame frame = renderer().render(top_down_scene(0.7), depth_only);
  EXPECT_FALSE(frame.depth.empty());
  EXPECT_TRUE(frame.color.empty());
  EXPECT_TRUE(frame.mask.empty());
}

}  // namespace
}  // namespace graspscope::render
