#include "graspscope/render/occupancy_map.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <fstream>
#include <map>

#include "graspscope/core/error.hpp"
#include "test_support.hpp"

namespace graspscope::render {
namespace {

// A table patch (z = 0) and a 4 cm cube's top (z = 0.04) seen from 0.7 m above.
std::vector<Eigen::Vector3f> scene_points() {
  std::vector<Eigen::Vector3f> points;
  for (int i = -50; i <= 50; ++i) {
    for (int j = -50; j <= 50; ++j) {
      const float x = i * 0.002f, y = j * 0.002f;
      const bool on_cube = std::abs(x) <= 0.02f && std::abs(y) <= 0.02f;
      points.emplace_back(x, y, on_cube ? 0.04f : 0.0f);
    }
  }
  return points;
}

TEST(OccupancyMap, RaysFreeTheSpaceAboveAndMarkTheSurfaces) {
  const OccupancyMap map(scene_points(), {0, 0, 0.7f}, 0.005);
  // Ray end points are occupied (queried at the very points inserted: their voxels).
  EXPECT_EQ(map.query({0.0, 0.0, 0.04f}), OccupancyMap::Cell::kOccupied);    // cube top
  EXPECT_EQ(map.query({0.08f, 0.08f, 0.0}), OccupancyMap::Cell::kOccupied);  // table
  EXPECT_EQ(map.query({0.0, 0.0, 0.3}), OccupancyMap::Cell::kFree);          // above the cube
  EXPECT_EQ(map.query({0.08, 0.0, 0.02}), OccupancyMap::Cell::kFree);        // beside the cube
  EXPECT_EQ(map.query({0.0, 0.0, 0.015}), OccupancyMap::Cell::kUnknown);     // inside: never seen
  EXPECT_EQ(map.query({0.0, 0.0, -0.05}), OccupancyMap::Cell::kUnknown);     // under the table
}

TEST(OccupancyMap, EveryLeafThatHoldsAPointIsOccupied) {
  const auto points = scene_points();
  const OccupancyMap map(points, {0, 0, 0.7f}, 0.005);
  for (const auto& p : points) {
    EXPECT_EQ(map.query(p.cast<double>()), OccupancyMap::Cell::kOccupied) << p.transpose();
  }
}

// Every finest leaf of a tree and whether it is occupied.
std::map<octomap::OcTreeKey, bool, bool (*)(const octomap::OcTreeKey&, const octomap::OcTreeKey&)>
finest_leaves(octomap::OcTree& tree) {
  std::map<octomap::OcTreeKey, bool, bool (*)(const octomap::OcTreeKey&, const octomap::OcTreeKey&)>
      leaves([](const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
        return std::lexicographical_compare(&a.k[0], &a.k[3], &b.k[0], &b.k[3]);
      });
  tree.expand();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    leaves[it.getKey()] = tree.isNodeOccupied(*it);
  }
  return leaves;
}

TEST(OccupancyMap, MatchesOctoMapsOwnInsertionOfEveryPoint) {
  // The reference: OctoMap's insertPointCloud() with a ray to every point. The same leaves must
  // be occupied, and nearly the same free: with fewer rays, leaves at the edge of the view stay
  // unknown (2.4 % here), and a few between the reference's rays become free.
  testing::ScratchDir dir;
  const auto points = scene_points();
  const Eigen::Vector3f origin(0.03f, -0.02f, 0.7f);
  const OccupancyMap map(points, origin, 0.005);
  map.write_bt(dir / "map.bt");
  octomap::OcTree ours(0.005), reference(0.005);
  ASSERT_TRUE(ours.readBinary((dir / "map.bt").string()));
  octomap::Pointcloud cloud;
  for (const auto& p : points) cloud.push_back(p.x(), p.y(), p.z());
  reference.insertPointCloud(cloud, octomap::point3d(origin.x(), origin.y(), origin.z()));
  const auto expected = finest_leaves(reference), got = finest_leaves(ours);
  std::size_t free = 0, free_here = 0;
  for (const auto& [key, occupied] : expected) {
    const auto it = got.find(key);
    if (occupied) {
      EXPECT_TRUE(it != got.end() && it->second) << "occupied leaf lost";
    } else {
      ++free;
      free_here += it != got.end() && !it->second;
    }
  }
  std::size_t new_free = 0;
  for (const auto& [key, occupied] : got) new_free += !expected.contains(key);
  EXPECT_GT(free_here, 0.97 * free) << free_here << " of " << free << " free leaves";
  EXPECT_LT(new_free, 0.001 * free) << new_free << " leaves free that the reference left unknown";
  // Built already pruned: OctoMap's prune() finds nothing to merge.
  octomap::OcTree again(0.005);
  ASSERT_TRUE(again.readBinary((dir / "map.bt").string()));
  const std::size_t nodes = again.size();
  again.prune();
  EXPECT_EQ(again.size(), nodes);
}

TEST(OccupancyMap, PointsBeyondTheRangeFreeSpaceUpToItAndOccupyNothing) {
  // Range 0.5 m from 0.7 m above: the table (0.7 m away) is beyond it, the cube's top (0.66 m)
  // too; the references are OctoMap's own insertion of every point with the same range.
  const auto points = scene_points();
  const Eigen::Vector3f origin(0, 0, 0.7f);
  const OccupancyMap map(points, origin, 0.005, 0.5);
  EXPECT_EQ(map.query({0.0, 0.0, 0.04}), OccupancyMap::Cell::kUnknown);
  EXPECT_EQ(map.query({0.0, 0.0, 0.25}), OccupancyMap::Cell::kFree);  // 0.45 m from the sensor
  EXPECT_EQ(map.query({0.0, 0.0, 0.15}), OccupancyMap::Cell::kUnknown);
  octomap::OcTree reference(0.005);
  octomap::Pointcloud cloud;
  for (const auto& p : points) cloud.push_back(p.x(), p.y(), p.z());
  reference.insertPointCloud(cloud, octomap::point3d(origin.x(), origin.y(), origin.z()), 0.5);
  std::size_t occupied = 0;
  for (auto it = reference.begin_leafs(), end = reference.end_leafs(); it != end; ++it)
    occupied += reference.isNodeOccupied(*it);
  EXPECT_EQ(occupied, 0u);
  const Eigen::Vector3f near(0, 0, 0.3f);  // a point in range among them is occupied
  auto with_near = points;
  with_near.push_back(near);
  EXPECT_EQ(OccupancyMap(with_near, origin, 0.005, 0.5).query(near.cast<double>()),
            OccupancyMap::Cell::kOccupied);
}

TEST(OccupancyMap, SameInputSameBytes) {
  testing::ScratchDir dir;
  OccupancyMap(scene_points(), {0, 0, 0.7f}, 0.005).write_bt(dir / "a.bt");
  OccupancyMap(scene_points(), {0, 0, 0.7f}, 0.005).write_bt(dir / "b.bt");
  const auto bytes = [](const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_GT(bytes(dir / "a.bt").size(), 1000u);
  EXPECT_TRUE(bytes(dir / "a.bt") == bytes(dir / "b.bt"));
}

TEST(OccupancyMap, BtFileRoundTrip) {
  testing::ScratchDir dir;
  const OccupancyMap map(scene_points(), {0, 0, 0.7f}, 0.01);
  map.write_bt(dir / "o.bt");
  const OccupancyMap back(dir / "o.bt");
  EXPECT_EQ(back.resolution(), 0.01);
  EXPECT_EQ(back.leaf_count(), map.leaf_count());
  EXPECT_EQ(back.query({0.0, 0.0, 0.04f}), OccupancyMap::Cell::kOccupied);
  testing::write_text(dir / "bad.bt", "garbage");
  EXPECT_THROW(OccupancyMap(dir / "bad.bt"), Error);
}

}  // namespace
}  // namespace graspscope::render
