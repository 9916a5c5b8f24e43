// Occupancy of a scene as an OctoMap OcTree, built from a point cloud: the leaves that hold points
// are occupied, those crossed by a ray from the sensor to the centroid of a leaf's points are
// free; written as .bt.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "graspscope/render/export.hpp"

namespace graspscope::render {

class GRASPSCOPE_RENDER_API OccupancyMap {
 public:
  // points and origin in one frame (usually world), metres; resolution is the leaf size; points
  // beyond max_range (when >= 0) only free space up to it. Error when the tree cannot reach
  // every point (OctoMap spans 32767 leaves each way) or a point is not finite.
  OccupancyMap(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& sensor_origin,
               double resolution, double max_range = -1.0);
  explicit OccupancyMap(const std::filesystem::path& bt_file);
  ~OccupancyMap();
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;

  double resolution() const;
  std::size_t leaf_count() const;
  // kUnknown where no ray passed.
  enum class Cell { kFree, kOccupied, kUnknown };
  Cell query(const Eigen::Vector3d& point) const;
  // Whether the centre of any occupied leaf lies inside the box (box frame -> map frame, centred,
  // half extents in metres); with in_view, also of any leaf no ray has crossed whose centre
  // in_view admits: space inside the camera's view that it did not see (behind surfaces, under
  // pixels without a return), as opposed to space outside the view.
  bool occupied_in_box(const Eigen::Isometry3d& box_pose, const Eigen::Vector3d& half_extents,
                       const std::function<bool(const Eigen::Vector3d&)>& in_view = {}) const;
  void write_bt(const std::filesystem::path& path) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

}  // namespace graspscope::render
