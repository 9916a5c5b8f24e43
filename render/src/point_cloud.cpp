#include "graspscope/render/point_cloud.hpp"

// pcl::VoxelGrid compiled here from its templates: linking libpcl_filters, which loads five more
// PCL libraries, adds 24 ms to the start of every process (graspscope --help: 16 -> 40 ms).
#define PCL_NO_PRECOMPILE
#include <pcl/common/common.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::render {
namespace {

// x, y, z as little-endian float32, point after point: the body of both binary formats.
std::string packed_xyz(const std::vector<Eigen::Vector3f>& points) {
  std::string body(points.size() * 3 * sizeof(float), '\0');
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::memcpy(body.data() + i * 3 * sizeof(float), points[i].data(), 3 * sizeof(float));
  }
  return body;
}

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// pcl::VoxelGrid numbers the cubes of the cloud's bounding box with 32-bit integers and, where
// they would overflow (a room seen at millimetres), returns the cloud unreduced with a warning on
// stderr. Such boxes are halved at a cube face until each part fits well below that bound; the
// cubes, aligned with the origin, are the same in every part.
void reduce_part(const Cloud::ConstPtr& cloud, const pcl::IndicesPtr& part, float leaf,
                 std::vector<Eigen::Vector3f>& out) {
  // The cube index of a coordinate exactly as pcl::VoxelGrid computes it.
  const float inverse = 1.0f / leaf;
  const auto cube = [inverse](float v) {
    return static_cast<std::int64_t>(std::floor(v * inverse));
  };
  Eigen::Vector4f lo, hi;
  pcl::getMinMax3D(*cloud, *part, lo, hi);
  std::int64_t cubes = 1;
  int widest = 0;
  std::int64_t widest_span = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const std::int64_t span = cube(hi[axis]) - cube(lo[axis]) + 1;
    cubes *= span;
    if (span > widest_span) {
      widest = axis;
      widest_span = span;
    }
  }
  if (cubes <= std::numeric_limits<std::int32_t>::max() / 8) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud);
    grid.setIndices(part);
    grid.setLeafSize(leaf, leaf, leaf);
    Cloud reduced;
    grid.filter(reduced);
    for (const auto& p : reduced) out.push_back(p.getVector3fMap());
    return;
  }
  const std::int64_t middle = cube(lo[widest]) + widest_span / 2;
  auto below = std::make_shared<pcl::Indices>(), above = std::make_shared<pcl::Indices>();
  for (const auto i : *part)
    ((cube((*cloud)[i].data[widest]) < middle) ? below : above)->push_back(i);
  reduce_part(cloud, below, leaf, out);
  reduce_part(cloud, above, leaf, out);
}

}  // namespace

std::vector<Eigen::Vector3f> voxel_grid_centroids(const std::vector<Eigen::Vector3f>& points,
                                                  double leaf) {
  if (!(leaf > 0) || !std::isfinite(leaf)) {
    throw Error("voxel-grid leaf must be a positive number of metres, got " + std::to_string(leaf));
  }
  std::vector<Eigen::Vector3f> out;
  if (points.empty()) return out;
  auto cloud = std::make_shared<Cloud>();
  cloud->reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (!p.allFinite()) {
      throw Error("voxel grid: point " + std::to_string(i) +
                  " is not finite (expected x, y, z in metres)");
    }
    cloud->emplace_back(p.x(), p.y(), p.z());
  }
  auto all = std::make_shared<pcl::Indices>(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) (*all)[i] = static_cast<pcl::index_t>(i);
  reduce_part(cloud, all, static_cast<float>(leaf), out);
  return out;
}

std::vector<Eigen::Vector3f> deproject_depth(const cv::Mat& depth, const CameraIntrinsics& k) {
  GS_CHECK(depth.type() == CV_32FC1, "depth must be float32");
  std::vector<Eigen::Vector3f> points;
  for (int r = 0; r < depth.rows; ++r) {
    const float* row = depth.ptr<float>(r);
    for (int c = 0; c < depth.cols; ++c) {
      if (!(row[c] > 0)) continue;
      points.push_back(k.deproject(Eigen::Vector2d(c, r), row[c]).cast<float>());
    }
  }
  return points;
}

std::vector<Eigen::Vector3f> transform_points(const std::vector<Eigen::Vector3f>& points,
                                              const RigidTransform& transform) {
  const Eigen::Matrix3f rotation = transform.rotation.cast<float>();
  const Eigen::Vector3f translation = transform.translation.cast<float>();
  std::vector<Eigen::Vector3f> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(rotation * p + translation);
  return out;
}

void write_pcd(const std::vector<Eigen::Vector3f>& points, const std::filesystem::path& path) {
  const std::string n = std::to_string(points.size());
  write_file_atomically(path,
                        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
                        "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
                            n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n +
                            "\nDATA binary\n" + packed_xyz(points));
}

void write_ply(const std::vector<Eigen::Vector3f>& points, const std::filesystem::path& path) {
  write_file_atomically(path, "ply\nformat binary_little_endian 1.0\nelement vertex " +
                                  std::to_string(points.size()) +
                                  "\nproperty float x\nproperty float y\nproperty float z\n"
                                  "end_header\n" +
                                  packed_xyz(points));
}

}  // namespace graspscope::render
