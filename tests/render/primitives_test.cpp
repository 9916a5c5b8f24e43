#include "graspscope/render/primitives.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "graspscope/render/mass_properties.hpp"

namespace graspscope::render {
namespace {

void expect_closed_and_outward(const TriangleMesh& mesh, const char* name) {
  const EdgeReport edges = edge_report(mesh);
  EXPECT_TRUE(edges.closed()) << name << ": boundary " << edges.boundary_edges << ", non-manifold "
                              << edges.nonmanifold_edges << ", misoriented "
                              << edges.misoriented_edges;
  EXPECT_GT(signed_volume(mesh), 0) << name;
}

TEST(Primitives, AllAreClosedAndOutward) {
  expect_closed_and_outward(make_box({0.1, 0.2, 0.3}), "box");
  expect_closed_and_outward(make_cylinder(0.02, 0.08, 32), "cylinder");
  expect_closed_and_outward(make_sphere(0.05, 2), "sphere");
  expect_closed_and_outward(make_l_shape(0.08, 0.06, 0.02, 0.025), "l_shape");
  expect_closed_and_outward(make_mug(0.035, 0.09, 0.005, 32), "mug");
}

TEST(Primitives, VolumesMatchGeometry) {
  EXPECT_NEAR(signed_volume(make_box({0.1, 0.2, 0.3})), 0.006, 1e-15);
  // A regular n-gon prism: (n / 2) r^2 sin(2 pi / n) h.
  const int n = 32;
  EXPECT_NEAR(signed_volume(make_cylinder(0.02, 0.08, n)),
              n / 2.0 * 0.02 * 0.02 * std::sin(2 * std::numbers::pi / n) * 0.08, 1e-15);
  // L: two legs minus the shared square.
  EXPECT_NEAR(signed_volume(make_l_shape(0.08, 0.06, 0.02, 0.025)),
              (0.08 * 0.02 + 0.06 * 0.02 - 0.02 * 0.02) * 0.025, 1e-15);
  // An icosphere is inscribed in its sphere and converges to it.
  const double ball = 4.0 / 3.0 * std::numbers::pi * std::pow(0.05, 3);
  EXPECT_LT(signed_volume(make_sphere(0.05, 4)), ball);
  EXPECT_NEAR(signed_volume(make_sphere(0.05, 4)), ball, 0.005 * ball);
}

TEST(Primitives, CentredOnTheOrigin) {
  for (const auto& mesh :
       {make_box({1, 2, 3}), make_cylinder(1, 2), make_l_shape(3, 2, 1, 1), make_mug(1, 2, 0.1)}) {
    EXPECT_LT(bounding_box(mesh).center().norm(), 1e-12);
  }
}

}  // namespace
}  // namespace graspscope::render
