// Ray casting against primitives with known surfaces: distances, points and outward normals.
#include "graspscope/render/mesh_ray_caster.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "graspscope/core/error.hpp"
#include "graspscope/render/primitives.hpp"

namespace graspscope::render {
namespace {

TEST(MeshRayCaster, HitsBoxFacesWithOutwardNormals) {
  const MeshRayCaster caster(make_box({0.06, 0.04, 0.03}));
  const auto hit = caster.cast({-0.1, 0.005, 0.002}, Eigen::Vector3d::UnitX(), 1.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 0.07, 1e-12);
  EXPECT_NEAR((hit->point - Eigen::Vector3d(-0.03, 0.005, 0.002)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((hit->outward_normal - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-12);
  // From inside the box, the first surface is the far face, seen from behind.
  const auto inside = caster.cast({0.0, 0.0, 0.0}, Eigen::Vector3d::UnitZ(), 1.0);
  ASSERT_TRUE(inside);
  EXPECT_NEAR(inside->distance, 0.015, 1e-12);
  EXPECT_GT(inside->outward_normal.dot(Eigen::Vector3d::UnitZ()), 0.99);
}

TEST(MeshRayCaster, MissesBesideAndBeyondReach) {
  const MeshRayCaster caster(make_box({0.06, 0.04, 0.03}));
  EXPECT_FALSE(caster.cast({-0.1, 0.05, 0.0}, Eigen::Vector3d::UnitX(), 1.0));
  EXPECT_FALSE(caster.cast({-0.1, 0.0, 0.0}, Eigen::Vector3d::UnitX(), 0.069));
}

TEST(MeshRayCaster, SphereHitsLieOnTheFacetedSurface) {
  const TriangleMesh sphere = make_sphere(0.05, 3);
  const MeshRayCaster caster(sphere);
  for (int k = 0; k < 50; ++k) {
    const double a = 0.37 * k, b = 0.11 * k;
    const Eigen::Vector3d dir(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b));
    const auto hit = caster.cast(-0.2 * dir, dir, 1.0);
    ASSERT_TRUE(hit);
    // The icosphere's facets lie within 1 % inside the true radius.
    EXPECT_LT(hit->point.norm(), 0.05 + 1e-9);
    EXPECT_GT(hit->point.norm(), 0.99 * 0.05);
    EXPECT_LT(hit->outward_normal.dot(dir), 0.0);  // a front face
  }
}

TEST(MeshRayCaster, EmptyMeshIsAnError) { EXPECT_THROW(MeshRayCaster(TriangleMesh{}), Error); }

}  // namespace
}  // namespace graspscope::render
