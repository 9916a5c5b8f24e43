#include "graspscope/render/mass_properties.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "graspscope/render/primitives.hpp"

namespace graspscope::render {
namespace {

Eigen::Matrix3d box_inertia(double mass, const Eigen::Vector3d& s) {
  return Eigen::Vector3d(mass * (s.y() * s.y() + s.z() * s.z()) / 12,
                         mass * (s.x() * s.x() + s.z() * s.z()) / 12,
                         mass * (s.x() * s.x() + s.y() * s.y()) / 12)
      .asDiagonal();
}

TEST(MassProperties, BoxMatchesAnalyticFormulas) {
  const Eigen::Vector3d size(0.1, 0.2, 0.3);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(1.0, -2.0, 0.5));
  pose.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const MassProperties m = mass_properties(transformed(make_box(size), pose), 500.0);
  EXPECT_TRUE(m.closed);
  EXPECT_FALSE(m.from_surface);
  EXPECT_TRUE(m.warnings.empty());
  EXPECT_NEAR(m.volume, 0.006, 1e-14);
  EXPECT_NEAR(m.mass, 3.0, 1e-11);
  EXPECT_LT((m.center_of_mass - pose.translation()).norm(), 1e-12);
  const Eigen::Matrix3d expected =
      pose.linear() * box_inertia(3.0, size) * pose.linear().transpose();
  EXPECT_LT((m.inertia - expected).norm(), 1e-12);
}

TEST(MassProperties, LShapeMatchesItsTwoBoxes) {
  // The L (legs 0.08 and 0.06, width 0.02) is a 0.08 x 0.02 box plus a 0.02 x 0.04 box.
  const double h = 0.025, rho = 1000;
  const TriangleMesh mesh = make_l_shape(0.08, 0.06, 0.02, h);
  const MassProperties m = mass_properties(mesh, rho);
  struct Part {
    Eigen::Vector3d size, centre;
  };
  // In the shape's own frame before centring: leg A spans x [0, 0.08], y [0, 0.02]; leg B spans
  // x [0, 0.02], y [0.02, 0.06]. The mesh was centred on its bounding box (0.04, 0.03, h / 2).
  const Eigen::Vector3d shift(0.04, 0.03, h / 2);
  const Part parts[] = {{{0.08, 0.02, h}, Eigen::Vector3d(0.04, 0.01, h / 2) - shift},
                        {{0.02, 0.04, h}, Eigen::Vector3d(0.01, 0.04, h / 2) - shift}};
  double mass = 0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const auto& p : parts) {
    const double pm = rho * p.size.prod();
    mass += pm;
    moment += pm * p.centre;
  }
  const Eigen::Vector3d com = moment / mass;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (const auto& p : parts) {
    const double pm = rho * p.size.prod();
    const Eigen::Vector3d d = p.centre - com;
    inertia += box_inertia(pm, p.size) +
               pm * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  EXPECT_NEAR(m.mass, mass, 1e-12);
  EXPECT_LT((m.center_of_mass - com).norm(), 1e-12);
  EXPECT_LT((m.inertia - inertia).norm(), 1e-12);
}

TEST(MassProperties, SphereConvergesToTheBall) {
  const double r = 0.05, rho = 1000;
  const MassProperties m = mass_properties(make_sphere(r, 5), rho);
  const double mass = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(m.mass, mass, 0.002 * mass);
  EXPECT_NEAR(m.inertia(0, 0), 0.4 * mass * r * r, 0.004 * 0.4 * mass * r * r);
  EXPECT_NEAR(m.inertia(0, 1), 0.0, 1e-12);
}

TEST(MassProperties, OpenMeshFallsBackToTheSurfaceWithAWarning) {
  TriangleMesh open = make_box({2, 2, 2});
  open.triangles.resize(open.triangles.size() - 2);  // drop the +x face
  const MassProperties m = mass_properties(open, 1.0);
  EXPECT_FALSE(m.closed);
  EXPECT_TRUE(m.from_surface);
  EXPECT_EQ(m.volume, 0.0);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("4 boundary"), std::string::npos) << m.warnings[0];
  // Five unit-area-density faces of area 4: the -x face pulls the centre to x = -1/5.
  EXPECT_NEAR(m.area, 20.0, 1e-12);
  EXPECT_NEAR(m.center_of_mass.x(), -0.2, 1e-12);
  EXPECT_NEAR(m.center_of_mass.y(), 0.0, 1e-12);
}

TEST(MassProperties, InwardWoundMeshIsFlippedWithAWarning) {
  TriangleMesh inward = make_box({1, 1, 1});
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  const MassProperties m = mass_properties(inward, 1.0);
  EXPECT_TRUE(m.closed);
  EXPECT_NEAR(m.volume, 1.0, 1e-14);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("inward"), std::string::npos);
}

TEST(MassProperties, MisorientedCopiesHaveTheOriginalsProperties) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(0.3, 0.1, -0.2));
  pose.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, -1, 2).normalized()));
  for (const TriangleMesh& original :
       {transformed(make_l_shape(0.08, 0.06, 0.02, 0.025), pose), make_cylinder(0.02, 0.07, 24)}) {
    const MassProperties expected = mass_properties(original);
    ASSERT_TRUE(expected.warnings.empty());
    TriangleMesh inside_out = original, half = original;
    for (auto& t : inside_out.triangles) std::swap(t[1], t[2]);
    for (std::size_t t = 0; t < half.triangles.size(); t += 2)
      std::swap(half.triangles[t][1], half.triangles[t][2]);
    for (const TriangleMesh* copy : {&inside_out, &half}) {
      const MassProperties m = mass_properties(*copy);
      EXPECT_TRUE(m.closed);
      EXPECT_FALSE(m.from_surface);
      EXPECT_FALSE(m.warnings.empty());  // the repair is reported
      EXPECT_NEAR(m.mass, expected.mass, 1e-12 * expected.mass);
      EXPECT_LT((m.center_of_mass - expected.center_of_mass).norm(), 1e-12);
      EXPECT_LT((m.inertia - expected.inertia).norm(), 1e-12 * expected.inertia.norm());
    }
  }
}

}  // namespace
}  // namespace graspscope::render
