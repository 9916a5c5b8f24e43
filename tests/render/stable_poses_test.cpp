#include "graspscope/render/stable_poses.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>

#include "graspscope/render/mass_properties.hpp"
#include "graspscope/render/primitives.hpp"

namespace graspscope::render {
namespace {

// Solid angle of an a x b rectangle seen from distance d above its centre.
double rectangle_solid_angle(double a, double b, double d) {
  return 4 * std::asin(a * b / std::sqrt((a * a + 4 * d * d) * (b * b + 4 * d * d)));
}

// The pose rests the mesh on z = 0 with the centre of mass above the origin, inside the support.
void expect_resting(const TriangleMesh& mesh, const Eigen::Vector3d& com, const StablePose& pose) {
  const TriangleMesh placed = transformed(mesh, pose.pose);
  EXPECT_NEAR(bounding_box(placed).min().z(), 0.0, 1e-12);
  const Eigen::Vector3d c = pose.pose * com;
  EXPECT_NEAR(c.x(), 0.0, 1e-12);
  EXPECT_NEAR(c.y(), 0.0, 1e-12);
  EXPECT_GT(c.z(), 0.0);
  EXPECT_LT((pose.pose.linear() * pose.face_normal - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  std::vector<Eigen::Vector2d> contacts;
  for (const auto& v : placed.vertices) {
    if (v.z() < 1e-9) contacts.push_back(v.head<2>());
  }
  ASSERT_GE(contacts.size(), 3u);
  // The origin is inside the convex hull of the contacts iff it lies left of (or on) every hull
  // edge, a hull edge being a pair of contacts with all other contacts on its left.
  bool some_side_positive = false, some_side_negative = false;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    for (std::size_t j = 0; j < contacts.size(); ++j) {
      if (i == j) continue;
      const Eigen::Vector2d e = contacts[j] - contacts[i];
      bool all_left = true;
      for (const auto& p : contacts) {
        const Eigen::Vector2d q = p - contacts[i];
        if (e.x() * q.y() - e.y() * q.x() < -1e-12) all_left = false;
      }
      if (!all_left) continue;  // not a hull edge
      const double side = e.x() * -contacts[i].y() - e.y() * -contacts[i].x();
      (side >= -1e-12 ? some_side_positive : some_side_negative) = true;
    }
  }
  EXPECT_FALSE(some_side_negative) << "centre of mass outside the support polygon";
  EXPECT_TRUE(some_side_positive);
}

TEST(StablePoses, BoxProbabilitiesAreFaceSolidAngles) {
  const Eigen::Vector3d s(0.03, 0.045, 0.06);
  const TriangleMesh box = make_box(s);
  const auto poses = stable_poses(box, Eigen::Vector3d::Zero());
  ASSERT_EQ(poses.size(), 6u);
  const double px = rectangle_solid_angle(s.y(), s.z(), s.x() / 2) / (4 * std::numbers::pi);
  const double py = rectangle_solid_angle(s.x(), s.z(), s.y() / 2) / (4 * std::numbers::pi);
  const double pz = rectangle_solid_angle(s.x(), s.y(), s.z() / 2) / (4 * std::numbers::pi);
  EXPECT_NEAR(2 * (px + py + pz), 1.0, 1e-12);  // the formula itself: six faces close the sphere
  const double expected[] = {px, px, py, py, pz, pz};
  double total = 0;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(poses[i].probability, expected[i], 1e-12) << i;
    total += poses[i].probability;
    expect_resting(box, Eigen::Vector3d::Zero(), poses[i]);
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  // The two most probable rest on the largest faces (normals along x).
  EXPECT_NEAR(std::abs(poses[0].face_normal.x()), 1.0, 1e-12);
}

TEST(StablePoses, UnstableFacesToppleOntoTheirNeighbours) {
  // Obtuse-triangle prism: the centre of mass of the triangle (0, 0), (0.1, 0), (0.14, 0.02) is
  // (0.08, 0.0067); its foot on the short side (0.1, 0)-(0.14, 0.02) falls outside that side, so
  // the object resting there topples. The other four hull faces hold.
  const TriangleMesh obtuse = make_prism({{0, 0}, {0.1, 0}, {0.14, 0.02}}, 0.05);
  const MassProperties m = mass_properties(obtuse);
  const auto poses = stable_poses(obtuse, m.center_of_mass, 0.0);
  ASSERT_EQ(poses.size(), 4u);
  double total = 0;
  for (const auto& p : poses) {
    total += p.probability;
    expect_resting(obtuse, m.center_of_mass, p);
    const Eigen::Vector3d short_side_normal = Eigen::Vector3d(0.02, -0.04, 0).normalized();
    EXPECT_GT((p.face_normal - short_side_normal).norm(), 0.1) << "the toppling face must not hold";
  }
  EXPECT_NEAR(total, 1.0, 1e-12);  // its probability went to a neighbour, none was lost
}

TEST(StablePoses, CutAndOrder) {
  const TriangleMesh cylinder = make_cylinder(0.02, 0.08, 48);
  const auto poses = stable_poses(cylinder, Eigen::Vector3d::Zero(), 0.01);
  // Each cap: 2 pi (1 - cos(theta)) / 4 pi for a disc seen under theta = atan(r / (h / 2)); the
  // 48-gon cap is slightly smaller than the disc.
  const double disc = (1 - std::cos(std::atan(0.02 / 0.04))) / 2;
  EXPECT_NEAR(poses[0].probability, disc, 0.01 * disc);
  EXPECT_NEAR(std::abs(poses[0].face_normal.z()), 1.0, 1e-12);
  for (std::size_t i = 1; i < poses.size(); ++i)
    EXPECT_LE(poses[i].probability, poses[i - 1].probability);
  for (const auto& p : poses) EXPECT_GE(p.probability, 0.01);
  EXPECT_EQ(poses.size(), 2u + 48u);  // caps plus every side facet (0.894 / 48 = 0.019 each)
  EXPECT_TRUE(stable_poses(make_sphere(0.05, 3), Eigen::Vector3d::Zero(), 0.01).empty());
}

// A box whose +z face is four triangles fanned around its centre, raised by `rise`: the hull has
// four slightly tilted facets there instead of one flat face.
TriangleMesh box_with_tented_top(const Eigen::Vector3d& size, double rise) {
  TriangleMesh box = make_box(size);
  const double top = size.z() / 2;
  const auto on_top = [&](const Eigen::Vector3i& t) {
    return box.vertices[t[0]].z() == top && box.vertices[t[1]].z() == top &&
           box.vertices[t[2]].z() == top;
  };
  std::vector<Eigen::Vector3i> lid;
  std::copy_if(box.triangles.begin(), box.triangles.end(), std::back_inserter(lid), on_top);
  std::erase_if(box.triangles, on_top);
  const int apex = static_cast<int>(box.vertices.size());
  box.vertices.emplace_back(0, 0, top + rise);
  // The lid's rim: edges of its two triangles not shared between them, kept in their direction so
  // the new triangles wind outward as the lid did.
  for (const auto& t : lid) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      const bool shared = std::any_of(lid.begin(), lid.end(), [&](const Eigen::Vector3i& u) {
        for (int m = 0; m < 3; ++m)
          if (u[m] == b && u[(m + 1) % 3] == a) return true;
        return false;
      });
      if (!shared) box.triangles.emplace_back(a, b, apex);
    }
  }
  return box;
}

TEST(StablePoses, NearlyCoplanarFacetsAreOnePose) {
  const Eigen::Vector3d s(0.03, 0.045, 0.06);
  // A rise of 1e-5 m tilts the four facets by 0.025 and 0.038 degrees (like Dex-Net's box.obj).
  const TriangleMesh tented = box_with_tented_top(s, 1e-5);
  ASSERT_EQ(tented.triangles.size(), 14u);
  const auto poses = stable_poses(tented, Eigen::Vector3d::Zero(), 0.0);
  ASSERT_EQ(poses.size(), 6u);
  // The four facets share the flat lid's rim, so together they subtend its solid angle exactly.
  const double pz = rectangle_solid_angle(s.x(), s.y(), s.z() / 2) / (4 * std::numbers::pi);
  double total = 0;
  int tops = 0;
  for (const auto& p : poses) {
    total += p.probability;
    if (p.face_normal.z() < 0.99) continue;
    ++tops;
    EXPECT_NEAR(p.probability, pz, 1e-12);
    EXPECT_GT(p.face_normal.z(), std::cos(kStablePoseMergeAngle));
    EXPECT_LT(p.face_normal.z(), 1.0 - 1e-12) << "the representative is one of the facets";
    expect_resting(tented, Eigen::Vector3d::Zero(), p);
  }
  EXPECT_EQ(tops, 1);
  EXPECT_NEAR(total, 1.0, 1e-12);
  // Tilted by 2 and 3 degrees, the facets are poses of their own.
  const double rise = std::tan(2 * std::numbers::pi / 180) * s.y() / 2;
  EXPECT_EQ(stable_poses(box_with_tented_top(s, rise), Eigen::Vector3d::Zero(), 0.0).size(), 9u);
}

}  // namespace
}  // namespace graspscope::render
