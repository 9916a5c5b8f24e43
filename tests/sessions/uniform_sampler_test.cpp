#include "graspscope/sessions/uniform_sampler.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "depth_window.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::sessions {
namespace {

constexpr double kOpening = 0.05;  // metres: the default gripper's
constexpr int kCount = 1000;       // random centres, unused by a grid

// A 640 x 480 table at 0.7 m with a raised 100 x 60 pixel block (0.66 m) on the mask.
struct Scene {
  cv::Mat depth{480, 640, CV_32FC1, cv::Scalar(0.7)};
  cv::Mat mask{480, 640, CV_8UC1, cv::Scalar(0)};
  Scene() {
    depth(cv::Rect(300, 200, 100, 60)).setTo(0.66f);
    mask(cv::Rect(300, 200, 100, 60)).setTo(1);
  }
};

TEST(UniformSampler, GridCoversTheImageOnAndOffTheObject) {
  const Scene scene;
  UniformSamplerOptions o;
  o.step = 10;
  o.angles = 4;
  RandomStream random(0);
  const UniformSample s =
      sample_uniform_grasps(scene.depth, o, kCount, kOpening, random, scene.mask);
  // Centres 45, 55, ... < 595 (55 columns) by 45, ..., < 435 (39 rows), four angles each.
  EXPECT_EQ(s.grasps.size(), 55u * 39u * 4u);
  ASSERT_EQ(s.on_object.size(), s.grasps.size());
  std::size_t on = 0;
  for (std::size_t i = 0; i < s.grasps.size(); ++i) {
    const Grasp2D& g = s.grasps[i];
    const bool inside =
        g.center.x() >= 300 && g.center.x() < 400 && g.center.y() >= 200 && g.center.y() < 260;
    EXPECT_EQ(s.on_object[i], inside);
    on += s.on_object[i];
    // Off the block's edges, the depth is the surface's plus the offset.
    const bool near_edge =
        g.center.x() >= 299 && g.center.x() <= 400 && g.center.y() >= 199 && g.center.y() <= 260;
    if (!near_edge) {
      EXPECT_NEAR(g.depth, (inside ? 0.66 : 0.7) + 0.02, 1e-6);
    }
  }
  EXPECT_EQ(on, 10u * 6u * 4u);  // 10 x 6 grid centres on the block
  EXPECT_NEAR(s.grasps[1].angle, std::numbers::pi / 4, 1e-15);
}

TEST(UniformSampler, RandomCentresStayInsideTheBorderAndRepeat) {
  const Scene scene;
  UniformSamplerOptions o;
  o.grid = false;
  RandomStream a(5), b(5);
  const auto sa = sample_uniform_grasps(scene.depth, o, 500, kOpening, a);
  const auto sb = sample_uniform_grasps(scene.depth, o, 500, kOpening, b);
  ASSERT_EQ(sa.grasps.size(), 500u);
  for (std::size_t i = 0; i < sa.grasps.size(); ++i) {
    const Grasp2D& g = sa.grasps[i];
    EXPECT_EQ(g.center, sb.grasps[i].center);
    EXPECT_GE(g.center.x(), 45);
    EXPECT_LE(g.center.x(), 640 - 45);
    EXPECT_GE(g.angle, 0.0);
    EXPECT_LT(g.angle, std::numbers::pi);
  }
}

TEST(UniformSampler, RandomCentresWithoutDepthAreAShortfall) {
  Scene scene;
  scene.depth(cv::Rect(0, 0, 320, 480)).setTo(0.0f);  // no return on the left half
  UniformSamplerOptions o;
  o.grid = false;
  RandomStream random(3);
  const auto s = sample_uniform_grasps(scene.depth, o, kCount, kOpening, random);
  // About half the centres (x uniform in [45, 595), no depth left of 320 and the window's pixel
  // beside it) have no depth.
  EXPECT_NEAR(static_cast<double>(s.rejected_depth) / kCount, (320 - 45) / 550.0, 0.06);
  EXPECT_EQ(s.grasps.size() + s.rejected_depth, static_cast<std::size_t>(kCount));
  EXPECT_EQ(s.shortfall(kCount), std::to_string(s.grasps.size()) +
                                     " of 1000 uniform grasps asked; " +
                                     std::to_string(s.rejected_depth) +
                                     " random centres had no depth within "
                                     "sampler.uniform.depth_window pixels");
  EXPECT_EQ(s.shortfall(s.grasps.size()), "");
  const cv::Mat small(80, 80, CV_32FC1, cv::Scalar(0.7));  // all border at 45 px
  const auto none = sample_uniform_grasps(small, o, 10, kOpening, random);
  EXPECT_EQ(none.shortfall(10),
            "0 of 10 uniform grasps asked; the image leaves no centre inside "
            "sampler.uniform.min_distance_from_border");
}

TEST(UniformSampler, CentresWithoutDepthAreCounted) {
  Scene scene;
  scene.depth(cv::Rect(0, 0, 320, 480)).setTo(0.0f);  // no return on the left half
  UniformSamplerOptions o;
  o.step = 20;
  o.angles = 1;
  RandomStream random(0);
  const auto s = sample_uniform_grasps(scene.depth, o, kCount, kOpening, random);
  EXPECT_GT(s.rejected_depth, 0u);
  for (const auto& g : s.grasps) {
    EXPECT_GE(g.center.x(), 319);
  }
  o.step = 0;
  EXPECT_THROW(sample_uniform_grasps(scene.depth, o, kCount, kOpening, random), Error);
}

TEST(DepthWindow, NearestReturnOnTheMask) {
  const Scene scene;
  EXPECT_NEAR(nearest_depth(scene.depth, {299, 230}, 1), 0.66,
              1e-6);  // the window reaches the block
  EXPECT_NEAR(nearest_depth(scene.depth, {298, 230}, 1), 0.7, 1e-6);
  EXPECT_EQ(nearest_depth(scene.depth, {100, 100}, 1, scene.mask), 0.0);  // off the mask
}

}  // namespace
}  // namespace graspscope::sessions
