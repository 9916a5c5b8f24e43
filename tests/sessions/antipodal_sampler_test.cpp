#include "graspscope/sessions/antipodal_sampler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <opencv2/core.hpp>

#include "graspscope/core/error.hpp"
#include "graspscope/render/primitives.hpp"
#include "graspscope/render/renderer.hpp"

namespace graspscope::sessions {
namespace {

constexpr double kOpening = 0.05;  // metres: the default gripper's

// A box of the given size on the table, rotated by yaw, seen straight down from 0.7 m.
render::Frame render_box(const Eigen::Vector3d& size, double yaw) {
  static std::unique_ptr<render::Renderer> renderer = render::make_renderer();
  render::Scene scene;
  scene.intrinsics = render::primesense_intrinsics();
  scene.camera_pose = render::top_down_camera(0.7);
  render::SceneObject box;
  box.mesh = std::make_shared<const render::TriangleMesh>(render::make_box(size));
  box.pose.translate(Eigen::Vector3d(0.01, -0.02, size.z() / 2));
  box.pose.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  scene.objects.push_back(box);
  return renderer->render(scene);
}

TEST(AntipodalSampler, GraspsOnABoxSpanItsNarrowSide) {
  const double yaw = 0.4;
  const Eigen::Vector3d size(0.03, 0.08, 0.04);  // only the 0.03 m side fits the 0.05 m opening
  const render::Frame frame = render_box(size, yaw);
  const auto k = render::primesense_intrinsics();
  RandomStream random(1);
  const AntipodalSample s = sample_antipodal_grasps(frame.depth, k, 50, {}, kOpening, random);
  ASSERT_GE(s.grasps.size(), 20u) << s.diagnostics.summary();
  EXPECT_EQ(s.diagnostics.accepted, s.grasps.size());
  // The box's x axis (its 0.03 m side) in the image: world x -> image x, world y -> image -y.
  const Eigen::Vector2d narrow(std::cos(yaw), -std::sin(yaw));
  const double top_depth = 0.7 - size.z();
  // Antipodal with mu = 0.8: the axis lies within atan(0.8) = 38.7 degrees of the side normals
  // (a little more for normals taken from pixelised edges).
  const double cone = std::atan(0.8);
  for (const Grasp2D& g : s.grasps) {
    EXPECT_GT(std::abs(g.axis().dot(narrow)), std::cos(cone + 0.05))
        << "axis across the narrow side";
    EXPECT_GE(g.depth, top_depth + 0.005 - 1e-3);
    EXPECT_LE(g.depth, top_depth + 0.04 + 1e-3);
    EXPECT_EQ(g.width, 0.05);
    ASSERT_TRUE(g.contacts.has_value());
    // The contacts lie on the two long sides: the box width apart along the side normal, give or
    // take the edge band (the steep gradient spans up to 2 downsampled = 4 image pixels on either
    // side of the outline, 1.26 mm each at this depth).
    const Eigen::Vector2d span = (*g.contacts)[1] - (*g.contacts)[0];
    EXPECT_NEAR(std::abs(span.dot(narrow)) * top_depth / 525, 0.03, 8 * top_depth / 525);
    EXPECT_GE(g.center.x(), 45);
    EXPECT_LT(g.center.x(), 640 - 45);
  }
}

TEST(AntipodalSampler, SameSeedSameGrasps) {
  const render::Frame frame = render_box({0.03, 0.05, 0.04}, 0.0);
  const auto k = render::primesense_intrinsics();
  RandomStream a(3), b(3), c(4);
  const auto sa = sample_antipodal_grasps(frame.depth, k, 30, {}, kOpening, a);
  const auto sb = sample_antipodal_grasps(frame.depth, k, 30, {}, kOpening, b);
  const auto sc = sample_antipodal_grasps(frame.depth, k, 30, {}, kOpening, c);
  ASSERT_FALSE(sa.grasps.empty()) << sa.diagnostics.summary();
  ASSERT_FALSE(sc.grasps.empty());
  ASSERT_EQ(sa.grasps.size(), sb.grasps.size());
  for (std::size_t i = 0; i < sa.grasps.size(); ++i) {
    EXPECT_EQ(sa.grasps[i].center, sb.grasps[i].center);
    EXPECT_EQ(sa.grasps[i].depth, sb.grasps[i].depth);
  }
  EXPECT_NE(sa.grasps[0].depth, sc.grasps[0].depth);
}

TEST(AntipodalSampler, DiagnosticsSayWhyNothingWasFound) {
  const auto k = render::primesense_intrinsics();
  RandomStream random(1);
  // A box wider than the gripper on every side.
  const auto wide = sample_antipodal_grasps(render_box({0.08, 0.09, 0.04}, 0.0).depth, k, 10, {},
                                            kOpening, random);
  EXPECT_TRUE(wide.grasps.empty());
  EXPECT_GT(wide.diagnostics.edge_pixels, 0u);
  EXPECT_GT(wide.diagnostics.pairs_within_width, 0u);  // neighbours along one side
  EXPECT_EQ(wide.diagnostics.pairs_opposed, 0u);       // but no opposite sides within the opening
  EXPECT_NE(wide.diagnostics.summary().find("within the opening faces each other"),
            std::string::npos)
      << wide.diagnostics.summary();
  // A flat table: no edges at all.
  cv::Mat flat(480, 640, CV_32FC1, cv::Scalar(0.7));
  const auto none = sample_antipodal_grasps(flat, k, 10, {}, kOpening, random);
  EXPECT_EQ(none.diagnostics.edge_pixels, 0u);
  EXPECT_NE(none.diagnostics.summary().find("no edges"), std::string::npos);
  // The whole box outside the mask: its edges are dropped, not silently ignored.
  const render::Frame frame = render_box({0.03, 0.05, 0.04}, 0.0);
  const cv::Mat empty_mask = cv::Mat::zeros(480, 640, CV_8UC1);
  const auto masked = sample_antipodal_grasps(frame.depth, k, 10, {}, kOpening, random, empty_mask);
  EXPECT_EQ(masked.diagnostics.edge_pixels, 0u);
  EXPECT_GT(masked.diagnostics.edge_pixels_off_mask, 0u);
  // Stage counts never grow down the pipeline.
  const auto s = sample_antipodal_grasps(frame.depth, k, 10, {}, kOpening, random, frame.mask);
  const auto& d = s.diagnostics;
  EXPECT_GE(d.pairs, d.pairs_within_width);
  EXPECT_GE(d.pairs_within_width, d.pairs_opposed);
  EXPECT_GE(d.pairs_opposed, d.pairs_antipodal);
  EXPECT_EQ(d.draws, d.rejected_width + d.rejected_border + d.rejected_depth +
                         d.rejected_too_close + d.accepted);
  EXPECT_EQ(d.accepted, 10u);
}

// One box cannot give 1000 grasps 2.5 px apart: the shortfall says how many it gave and the
// stage that ran dry, from the stage counts.
TEST(AntipodalSampler, AShortfallNamesTheStageThatRanDry) {
  const auto k = render::primesense_intrinsics();
  const render::Frame frame = render_box({0.03, 0.05, 0.04}, 0.0);
  RandomStream random(1);
  const auto all = sample_antipodal_grasps(frame.depth, k, 1000, {}, kOpening, random, frame.mask);
  const SamplerDiagnostics& d = all.diagnostics;
  ASSERT_LT(d.accepted, 1000u);
  ASSERT_GT(d.accepted, 0u);
  EXPECT_EQ(d.draws, d.pairs_antipodal) << "every pair drawn: " << d.summary();
  // The box stands well inside the image: closeness alone rejects.
  ASSERT_EQ(d.rejected_border + d.rejected_depth + d.rejected_width, 0u) << d.summary();
  EXPECT_EQ(d.shortfall(1000),
            std::to_string(d.accepted) +
                " of 1000 antipodal grasps asked; the sampler ran dry: the "
                "antipodal pairs ran out (all " +
                std::to_string(d.pairs_antipodal) + " drawn, from " +
                std::to_string(d.edge_pixels) +
                " edge pixels); rejected: " + std::to_string(d.rejected_too_close) +
                " too close to a grasp already kept (sampler.min_grasp_distance)");
  EXPECT_EQ(d.shortfall(d.accepted), "") << "as many as asked";
  EXPECT_EQ(d.shortfall(d.accepted - 1), "");

  // Fewer draws allowed than pairs: the draws ran out, and the grasps are fewer still.
  AntipodalSamplerOptions few;
  few.max_rejection_samples = 40;
  const auto some =
      sample_antipodal_grasps(frame.depth, k, 1000, few, kOpening, random, frame.mask);
  EXPECT_EQ(some.diagnostics.draws, 40u);
  EXPECT_NE(
      some.diagnostics.shortfall(1000).find(
          "the draws ran out (40 drawn, as many as sampler.max_rejection_samples allows, of " +
          std::to_string(some.diagnostics.pairs_antipodal) + " antipodal pairs)"),
      std::string::npos)
      << some.diagnostics.shortfall(1000);

  // Nothing at all: the stage before the draws that left no pair.
  cv::Mat flat(480, 640, CV_32FC1, cv::Scalar(0.7));
  const auto none = sample_antipodal_grasps(flat, k, 10, {}, kOpening, random);
  EXPECT_EQ(none.diagnostics.shortfall(10),
            "0 of 10 antipodal grasps asked; the sampler ran dry: no edges: the depth image is "
            "flat at this threshold");
}

TEST(AntipodalSampler, BorderDistanceIsEnforced) {
  const auto k = render::primesense_intrinsics();
  AntipodalSamplerOptions o;
  o.min_distance_from_border = 300;  // nothing in a 640 x 480 image is that far from a border
  RandomStream random(1);
  const auto s = sample_antipodal_grasps(render_box({0.03, 0.05, 0.04}, 0.0).depth, k, 10, o,
                                         kOpening, random);
  EXPECT_TRUE(s.grasps.empty());
  EXPECT_GT(s.diagnostics.rejected_border, 0u);
  EXPECT_EQ(s.diagnostics.rejected_border + s.diagnostics.rejected_width, s.diagnostics.draws);
  EXPECT_NE(s.diagnostics.summary().find("border"), std::string::npos);
}

// The mean angle between each edge point's normal and the nearest side's true outward normal, for
// an axis-aligned box footprint [x0, x1] x [y0, y1] in pixels.
double mean_normal_error(const AntipodalSample& s, double x0, double x1, double y0, double y1) {
  double sum = 0;
  for (const auto& e : s.edges) {
    const double dx0 = std::abs(e.pixel.x() - x0), dx1 = std::abs(e.pixel.x() - x1);
    const double dy0 = std::abs(e.pixel.y() - y0), dy1 = std::abs(e.pixel.y() - y1);
    const double nearest = std::min({dx0, dx1, dy0, dy1});
    const Eigen::Vector2d truth = nearest == dx0   ? Eigen::Vector2d(-1, 0)
                                  : nearest == dx1 ? Eigen::Vector2d(1, 0)
                                  : nearest == dy0 ? Eigen::Vector2d(0, -1)
                                                   : Eigen::Vector2d(0, 1);
    sum += std::acos(std::clamp(e.normal.dot(truth), -1.0, 1.0));
  }
  return sum / static_cast<double>(s.edges.size());
}

TEST(AntipodalSampler, SmoothedNormalsAreMoreRobustToDepthNoise) {
  // A 100 x 60 pixel block 4 cm above the table, with 1.5 mm Gaussian depth noise.
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.7));
  depth(cv::Rect(270, 210, 100, 60)).setTo(0.66f);
  cv::Mat noise(depth.size(), CV_32FC1);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 0.0015);
  depth += noise;
  const auto k = render::primesense_intrinsics();
  AntipodalSamplerOptions first_order, smoothed, curvature;
  smoothed.normals = NormalEstimate::kSmoothedGradient;
  curvature.normals = NormalEstimate::kCurvature;
  RandomStream a(1), b(1), c2(1);
  const auto s1 = sample_antipodal_grasps(depth, k, 20, first_order, kOpening, a);
  const auto s2 = sample_antipodal_grasps(depth, k, 20, smoothed, kOpening, b);
  const auto s3 = sample_antipodal_grasps(depth, k, 20, curvature, kOpening, c2);
  ASSERT_GT(s1.edges.size(), 100u);
  ASSERT_EQ(s1.edges.size() + s1.diagnostics.edge_pixels_without_normal,
            s2.edges.size() + s2.diagnostics.edge_pixels_without_normal);  // the same edge pixels
  const double e1 = mean_normal_error(s1, 270, 370, 210, 270);
  const double e2 = mean_normal_error(s2, 270, 370, 210, 270);
  const double e3 = mean_normal_error(s3, 270, 370, 210, 270);
  EXPECT_LT(e2, 0.7 * e1) << "first order " << e1 << " rad, smoothed " << e2 << " rad";
  EXPECT_LT(e3, 0.7 * e1) << "first order " << e1 << " rad, curvature " << e3 << " rad";
  std::printf(
      "mean normal error on noisy depth: first order %.3f, smoothed %.3f, curvature %.3f rad\n", e1,
      e2, e3);
  // On the noise-free block both agree closely with the truth away from the corners.
  cv::Mat clean(480, 640, CV_32FC1, cv::Scalar(0.7));
  clean(cv::Rect(270, 210, 100, 60)).setTo(0.66f);
  for (const auto& options : {smoothed, curvature}) {
    RandomStream c(1);
    EXPECT_LT(mean_normal_error(sample_antipodal_grasps(clean, k, 1, options, kOpening, c), 270,
                                370, 210, 270),
              0.2);
  }
}

TEST(AntipodalSampler, BadOptionsAreErrors) {
  AntipodalSamplerOptions o;
  o.friction = -1;
  EXPECT_THROW(o.validate("session.yaml"), Error);
  o = {};
  o.min_depth_offset = 0.05;
  EXPECT_THROW(o.validate("session.yaml"), Error);
}

}  // namespace
}  // namespace graspscope::sessions
