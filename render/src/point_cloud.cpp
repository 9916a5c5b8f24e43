#include "graspscope/render/point_cloud.hpp"

#include <cstring>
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

}  // namespace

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
