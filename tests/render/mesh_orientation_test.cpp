#include "graspscope/render/mesh_orientation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "graspscope/render/mass_properties.hpp"
#include "graspscope/render/primitives.hpp"

namespace graspscope::render {
namespace {

void flip(TriangleMesh& mesh, std::size_t t) {
  std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
}

// Orienting reverses corner order only, so a repaired copy of a primitive (closed, outward) must
// be that primitive triangle for triangle.
void expect_same_triangles(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t t = 0; t < a.triangles.size(); ++t)
    EXPECT_EQ(a.triangles[t], b.triangles[t]) << "triangle " << t;
}

TEST(MeshOrientation, OutwardMeshIsLeftAlone) {
  TriangleMesh box = make_box({0.1, 0.2, 0.3});
  const OrientationReport r = orient_outward(box);
  EXPECT_EQ(r.parts, 1u);
  EXPECT_EQ(r.flipped_triangles, 0u);
  EXPECT_TRUE(orientation_warnings(r).empty());
  expect_same_triangles(box, make_box({0.1, 0.2, 0.3}));
}

TEST(MeshOrientation, InsideOutBoxAndCylinderAreTurnedOutward) {
  for (const TriangleMesh& original : {make_box({0.1, 0.2, 0.3}), make_cylinder(0.02, 0.08, 32)}) {
    TriangleMesh mesh = original;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) flip(mesh, t);
    ASSERT_LT(signed_volume(mesh), 0);
    const OrientationReport r = orient_outward(mesh);
    EXPECT_EQ(r.inside_out_parts, 1u);
    EXPECT_EQ(r.disagreeing_triangles, 0u);
    EXPECT_EQ(r.flipped_triangles, original.triangles.size());
    expect_same_triangles(mesh, original);
    const auto warnings = orientation_warnings(r);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("wound inward"), std::string::npos) << warnings[0];
  }
}

TEST(MeshOrientation, HalfFlippedFacesAreRepaired) {
  const TriangleMesh original = make_sphere(0.05, 2);
  TriangleMesh mesh = original;
  std::size_t flipped = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); t += 2, ++flipped) flip(mesh, t);
  ASSERT_FALSE(edge_report(mesh).closed());
  const OrientationReport r = orient_outward(mesh);
  EXPECT_EQ(r.disagreeing_triangles, flipped);
  EXPECT_EQ(r.flipped_triangles, flipped);
  EXPECT_EQ(r.inside_out_parts, 0u);
  expect_same_triangles(mesh, original);
  EXPECT_TRUE(edge_report(mesh).closed());
}

TEST(MeshOrientation, MostlyFlippedFacesCountAsInsideOut) {
  const TriangleMesh original = make_cylinder(0.02, 0.08, 24);
  TriangleMesh mesh = original;
  std::size_t kept = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (t % 4 == 0)
      ++kept;
    else
      flip(mesh, t);
  }
  const OrientationReport r = orient_outward(mesh);
  EXPECT_EQ(r.inside_out_parts, 1u);
  EXPECT_EQ(r.disagreeing_triangles, kept);  // the few that were right disagreed with the rest
  EXPECT_EQ(r.flipped_triangles, original.triangles.size() - kept);
  expect_same_triangles(mesh, original);
}

// A unit box without its +z lid (the two triangles whose corners all have z = 0.5).
TriangleMesh open_box() {
  TriangleMesh box = make_box({1, 1, 1});
  std::erase_if(box.triangles, [&](const Eigen::Vector3i& t) {
    return box.vertices[t[0]].z() > 0.4 && box.vertices[t[1]].z() > 0.4 &&
           box.vertices[t[2]].z() > 0.4;
  });
  return box;
}

TEST(MeshOrientation, OpenBoxWithMixedWindingGetsOneOutwardWinding) {
  const TriangleMesh original = open_box();
  ASSERT_EQ(original.triangles.size(), 10u);
  for (bool inside_out : {false, true}) {
    TriangleMesh mesh = original;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      if ((t % 3 == 0) != inside_out) flip(mesh, t);
    }
    const EdgeReport before = edge_report(mesh);
    ASSERT_GT(before.misoriented_edges, 0u);
    orient_outward(mesh);
    const EdgeReport after = edge_report(mesh);
    EXPECT_EQ(after.misoriented_edges, 0u);
    EXPECT_EQ(after.boundary_edges, 4u);  // the rim stays open
    expect_same_triangles(mesh, original);
  }
}

TEST(MeshOrientation, FlatOpenSheetKeepsItsMajorityWinding) {
  // Four triangles of a unit square fanned around its centre, normals +z; one flipped. A flat
  // sheet encloses nothing, so the three that agree decide.
  TriangleMesh sheet;
  sheet.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0}};
  sheet.triangles = {{0, 1, 4}, {1, 2, 4}, {3, 2, 4}, {3, 0, 4}};
  const OrientationReport r = orient_outward(sheet);
  EXPECT_EQ(r.undecided_parts, 1u);
  EXPECT_EQ(r.disagreeing_triangles, 1u);
  EXPECT_EQ(edge_report(sheet).misoriented_edges, 0u);
  for (const auto& t : sheet.triangles) {
    const Eigen::Vector3d n = (sheet.vertices[t[1]] - sheet.vertices[t[0]])
                                  .cross(sheet.vertices[t[2]] - sheet.vertices[t[0]]);
    EXPECT_GT(n.z(), 0);
  }
}

TEST(MeshOrientation, EachPartIsOrientedOnItsOwn) {
  TriangleMesh mesh = make_box({0.1, 0.1, 0.1});
  TriangleMesh inside_out =
      transformed(make_box({0.05, 0.05, 0.05}), Eigen::Isometry3d(Eigen::Translation3d(0.2, 0, 0)));
  for (std::size_t t = 0; t < inside_out.triangles.size(); ++t) flip(inside_out, t);
  append(mesh, inside_out);
  const OrientationReport r = orient_outward(mesh);
  EXPECT_EQ(r.parts, 2u);
  EXPECT_EQ(r.inside_out_parts, 1u);
  EXPECT_EQ(r.flipped_triangles, 12u);
  EXPECT_NEAR(signed_volume(mesh), 0.1 * 0.1 * 0.1 + 0.05 * 0.05 * 0.05, 1e-15);
}

TEST(MeshOrientation, MobiusStripHasOneEdgeNoWindingFixes) {
  // A strip of 2 N triangles in a ring: its dual graph is one cycle, so propagation leaves exactly
  // one shared edge across which the half twist makes the windings disagree.
  const int n = 12;
  TriangleMesh strip;
  for (int i = 0; i < n; ++i) {
    const double theta = 2 * std::numbers::pi * i / n;
    const Eigen::Vector3d centre(std::cos(theta), std::sin(theta), 0);
    const Eigen::Vector3d across =
        0.2 * (std::cos(theta / 2) * centre + std::sin(theta / 2) * Eigen::Vector3d::UnitZ());
    strip.vertices.push_back(centre + across);
    strip.vertices.push_back(centre - across);
  }
  for (int i = 0; i < n; ++i) {
    const int a = 2 * i, b = 2 * i + 1;
    // After a full turn the half twist has swapped the strip's two rims.
    const int c = i + 1 < n ? 2 * (i + 1) : 1, d = i + 1 < n ? 2 * (i + 1) + 1 : 0;
    strip.triangles.emplace_back(a, b, c);
    strip.triangles.emplace_back(b, d, c);
  }
  const OrientationReport r = orient_outward(strip);
  EXPECT_EQ(r.parts, 1u);
  EXPECT_EQ(r.conflicting_edges, 1u);
  const auto warnings = orientation_warnings(r);
  EXPECT_TRUE(std::any_of(warnings.begin(), warnings.end(), [](const std::string& w) {
    return w.find("not orientable") != std::string::npos;
  }));
}

}  // namespace
}  // namespace graspscope::render
