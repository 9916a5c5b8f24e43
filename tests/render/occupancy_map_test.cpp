#include "graspscope/render/occupancy_map.hpp"

#include <gtest/gtest.h>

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
