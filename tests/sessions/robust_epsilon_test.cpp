// Robust epsilon: the mean of its per-perturbation samples, reproducible from the seed, equal to
// the nominal epsilon without noise, and the perturbation algebra (object motions about the
// centre of mass) checked by hand.
#include "graspscope/sessions/robust_epsilon.hpp"

#include <gtest/gtest.h>

#include <numeric>

#include "graspscope/core/error.hpp"
#include "graspscope/render/primitives.hpp"

namespace graspscope::sessions {
namespace {

const GraspableObject& box() {
  static const GraspableObject object(render::make_box({0.06, 0.04, 0.03}));
  return object;
}

const JawGrasp kGrasp{{0, 0.005, 0.002}, {1, 0, 0}, 0.08};

TEST(RobustEpsilon, IsTheMeanOfItsSamples) {
  RandomStream random(4);
  const auto draws = sample_perturbations({}, 0.5, random);
  ASSERT_EQ(draws.size(), 25u);
  const RobustEpsilon r = robust_ferrari_canny(box(), kGrasp, {}, draws);
  ASSERT_EQ(r.samples.size(), 25u);
  EXPECT_NEAR(r.mean, std::accumulate(r.samples.begin(), r.samples.end(), 0.0) / 25, 1e-15);
  // Each sample is the epsilon of its perturbed grasp with its friction.
  for (std::size_t i = 0; i < draws.size(); ++i) {
    FerrariCannyParams p;
    p.friction = draws[i].friction;
    EXPECT_EQ(r.samples[i],
              ferrari_canny(box(), perturbed_grasp(kGrasp, draws[i], {0, 0, 0}), p).epsilon);
  }
  // The friction noise alone makes the samples differ.
  EXPECT_GT(*std::max_element(r.samples.begin(), r.samples.end()),
            *std::min_element(r.samples.begin(), r.samples.end()));
}

TEST(RobustEpsilon, IsReproducibleAndNoiselessEqualsNominal) {
  RandomStream a(9), b(9);
  const auto ra = robust_ferrari_canny(box(), kGrasp, {}, sample_perturbations({}, 0.5, a));
  const auto rb = robust_ferrari_canny(box(), kGrasp, {}, sample_perturbations({}, 0.5, b));
  EXPECT_EQ(ra.samples, rb.samples);
  PoseUncertainty none;
  none.grasp_translation_sigma = none.grasp_rotation_sigma = 0;
  none.object_translation_sigma = none.object_rotation_sigma = none.friction_sigma = 0;
  none.samples = 5;
  const auto exact = robust_ferrari_canny(box(), kGrasp, {}, sample_perturbations(none, 0.5, a));
  EXPECT_DOUBLE_EQ(exact.mean, ferrari_canny(box(), kGrasp, {}).epsilon);
}

TEST(RobustEpsilon, FrictionIsTruncatedAtZero) {
  PoseUncertainty wide;
  wide.friction_sigma = 2.0;
  wide.samples = 2000;
  RandomStream random(1);
  for (const Perturbation& p : sample_perturbations(wide, 0.1, random)) EXPECT_GE(p.friction, 0);
}

TEST(RobustEpsilon, ObjectMotionsTurnAboutTheCentreOfMass) {
  Perturbation p;
  p.object.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.object.translation() = Eigen::Vector3d(0.01, 0, 0);
  const Eigen::Vector3d com(0.1, 0, 0);
  JawGrasp g{{0.1, 0.02, 0}, {1, 0, 0}, 0.05};
  // The object turns a quarter about z through com and moves +x: in its own frame the gripper
  // sits at com + R^T (c - com - t) = (0.1, 0, 0) + R^T (-0.01, 0.02, 0).
  const JawGrasp moved = perturbed_grasp(g, p, com);
  EXPECT_NEAR((moved.center - Eigen::Vector3d(0.12, 0.01, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((moved.axis - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(moved.width, 0.05);
}

TEST(RobustEpsilon, BadUncertaintyIsAnError) {
  PoseUncertainty u;
  u.samples = 0;
  EXPECT_THROW(u.validate("test"), Error);
  u = {};
  u.object_rotation_sigma = -1;
  EXPECT_THROW(u.validate("test"), Error);
}

}  // namespace
}  // namespace graspscope::sessions
