// Ferrari-Canny epsilon on meshes: contacts and normals on boxes and cylinders, the cases with
// known answers (beside the object, two hard contacts, no friction), and epsilon against the
// independent NumPy/SciPy implementation (bench/ferrari_canny_numpy.py: its own ray casting
// and scipy.spatial.ConvexHull) on the same grasps.
#include "graspscope/sessions/ferrari_canny.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "graspscope/core/error.hpp"
#include "graspscope/core/npy.hpp"
#include "graspscope/render/mesh_io.hpp"
#include "graspscope/render/primitives.hpp"
#include "test_support.hpp"

namespace graspscope::sessions {
namespace {

const render::TriangleMesh& box() {
  static const render::TriangleMesh mesh = render::make_box({0.06, 0.04, 0.03});
  return mesh;
}

TEST(FerrariCanny, BoxGraspThroughTheCentreHasForceClosure) {
  const GraspableObject object(box());
  EXPECT_NEAR(object.center_of_mass().norm(), 0.0, 1e-12);
  EXPECT_NEAR(object.default_torque_scale(), 1.0 / 0.02, 1e-9);  // median of 0.03, 0.02, 0.015
  const EpsilonResult r = ferrari_canny(object, {{0, 0.005, 0.002}, {1, 0, 0}, 0.08}, {});
  ASSERT_TRUE(r.contacts.contacts);
  const auto& c = *r.contacts.contacts;
  EXPECT_NEAR((c[0].point - Eigen::Vector3d(-0.03, 0.005, 0.002)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((c[1].point - Eigen::Vector3d(0.03, 0.005, 0.002)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((c[0].normal - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-12);  // inward
  EXPECT_NEAR((c[1].normal - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_TRUE(r.force_closure);
  EXPECT_GT(r.epsilon, 0.0);
  // Forces applied on the line through both contacts have no torque about that line, so along
  // the direction of that torque only the torsion columns reach out, by s pi r^2 mu at most:
  // the ball cannot be larger.
  EXPECT_LE(r.epsilon, 50.0 * M_PI * 0.005 * 0.005 * 0.5 + 1e-12);
}

// A mesh built in code inside out (every triangle wound inward) is turned outward: its jaws meet
// the surface from outside, with the same epsilon as the original and a warning.
TEST(FerrariCanny, AnInsideOutMeshInMemoryIsOrientedFirst) {
  render::TriangleMesh inside_out = box();
  for (auto& t : inside_out.triangles) std::swap(t[1], t[2]);
  const GraspableObject original(box()), flipped(inside_out);
  const JawGrasp grasp{{0, 0.005, 0.002}, {1, 0, 0}, 0.08};
  const EpsilonResult a = ferrari_canny(original, grasp, {});
  const EpsilonResult b = ferrari_canny(flipped, grasp, {});
  ASSERT_TRUE(b.contacts.contacts) << contact_failure_name(b.contacts.failure);
  EXPECT_NEAR(b.epsilon, a.epsilon, 1e-15);
  EXPECT_GT(b.epsilon, 0.0);
  EXPECT_TRUE(original.warnings().empty());
  EXPECT_FALSE(flipped.warnings().empty());
}

TEST(FerrariCanny, GraspsBesideOrTooNarrowScoreZero) {
  const GraspableObject object(box());
  const EpsilonResult beside = ferrari_canny(object, {{0, 0.05, 0}, {1, 0, 0}, 0.08}, {});
  EXPECT_EQ(beside.contacts.failure, ContactFailure::kMissed);
  EXPECT_EQ(beside.epsilon, 0.0);
  EXPECT_FALSE(beside.force_closure);
  const EpsilonResult narrow = ferrari_canny(object, {{0, 0, 0}, {1, 0, 0}, 0.05}, {});
  EXPECT_EQ(narrow.contacts.failure, ContactFailure::kJawInside);
  EXPECT_EQ(narrow.epsilon, 0.0);
}

TEST(FerrariCanny, TwoHardContactsAndNoFrictionScoreZero) {
  const GraspableObject object(box());
  const JawGrasp grasp{{0, 0.005, 0.002}, {1, 0, 0}, 0.08};
  FerrariCannyParams hard;
  hard.soft_fingers = false;
  const EpsilonResult r = ferrari_canny(object, grasp, hard);
  EXPECT_TRUE(r.force_closure);  // the line test passes, but nothing resists torsion
  EXPECT_EQ(r.epsilon, 0.0);
  FerrariCannyParams frictionless;
  frictionless.friction = 0.0;
  EXPECT_EQ(ferrari_canny(object, grasp, frictionless).epsilon, 0.0);
  // Epsilon grows with friction towards that point.
  double previous = 0.0;
  for (double mu : {0.05, 0.2, 0.5, 1.0}) {
    FerrariCannyParams p;
    p.friction = mu;
    const double eps = ferrari_canny(object, grasp, p).epsilon;
    EXPECT_GT(eps, previous) << "mu " << mu;
    previous = eps;
  }
}

TEST(FerrariCanny, ForceClosureFollowsTheFrictionCone) {
  const Eigen::Vector3d tilted = Eigen::Vector3d(1, std::tan(0.4), 0).normalized();  // 0.4 rad
  std::array<Contact, 2> c{Contact{{0, 0, 0}, tilted, {1, 0, 0}},
                           Contact{{0.05, 0, 0}, {-1, 0, 0}, {-1, 0, 0}}};
  EXPECT_TRUE(force_closure(c, std::tan(0.41)));
  EXPECT_FALSE(force_closure(c, std::tan(0.39)));
}

TEST(FerrariCanny, BadParametersAreErrors) {
  FerrariCannyParams p;
  p.cone_facets = 2;
  EXPECT_THROW(p.validate("test"), Error);
  p = {};
  p.friction = -0.1;
  EXPECT_THROW(p.validate("test"), Error);
  p = {};
  p.finger_radius = 0;
  EXPECT_THROW(p.validate("test"), Error);
}

// Random grasps roughly through the object, with random axes, as rows [c, a, w].
std::vector<double> random_grasps(std::size_t n, double spread, double width, unsigned seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> rows;
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d axis(normal(random), normal(random), normal(random));
    axis.normalize();
    for (int k = 0; k < 3; ++k) rows.push_back(spread * normal(random));
    for (int k = 0; k < 3; ++k) rows.push_back(axis[k]);
    rows.push_back(width);
  }
  return rows;
}

// graspscope's epsilons against the Python implementation's, which casts its own rays.
void expect_matches_python(const render::TriangleMesh& mesh, const FerrariCannyParams& params,
                           double spread, double width) {
  testing::ScratchDir dir;
  render::write_mesh(mesh, dir / "mesh.obj");
  const render::TriangleMesh written = render::load_mesh(dir / "mesh.obj").mesh;
  const std::size_t n = 150;
  const std::vector<double> rows = random_grasps(n, spread, width, 3);
  write_npy(dir / "grasps.npy", make_npy(NpyType::kFloat64, {n, 7}, rows.data()));
  std::string flags = " --friction " + std::to_string(params.friction) + " --cone-facets " +
                      std::to_string(params.cone_facets);
  if (!params.soft_fingers) flags += " --no-soft-fingers";
  const auto result = testing::run_command(
      "/usr/bin/python3 " + (testing::source_dir() / "bench/ferrari_canny_numpy.py").string() +
      " --mesh " + (dir / "mesh.obj").string() + " --grasps " + (dir / "grasps.npy").string() +
      " --out " + (dir / "eps.npy").string() + flags);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto python = read_npy(dir / "eps.npy");
  ASSERT_EQ(python.element_count(), n);

  const GraspableObject object(written);
  int positive = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double* r = &rows[7 * i];
    const JawGrasp grasp{{r[0], r[1], r[2]}, {r[3], r[4], r[5]}, r[6]};
    const double expected = python.values<double>()[i];
    positive += expected > 0;
    EXPECT_NEAR(ferrari_canny(object, grasp, params).epsilon, expected, 1e-9 + 1e-6 * expected)
        << "grasp " << i;
  }
  EXPECT_GT(positive, 10);  // enough grasps with force closure to mean something
  EXPECT_LT(positive, static_cast<int>(n));
}

TEST(FerrariCanny, MatchesScipyReferenceOnBoxes) { expect_matches_python(box(), {}, 0.008, 0.12); }

TEST(FerrariCanny, MatchesScipyReferenceOnCylinders) {
  FerrariCannyParams p;
  p.friction = 0.8;
  p.cone_facets = 6;
  expect_matches_python(render::make_cylinder(0.03, 0.1, 32), p, 0.01, 0.1);
}

}  // namespace
}  // namespace graspscope::sessions
