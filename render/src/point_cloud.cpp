#include "graspscope/render/point_cloud.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <map>
#include <sstream>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::render {
namespace {

pcl::PointCloud<pcl::PointXYZ> to_pcl(const std::vector<Eigen::Vector3f>& points) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.reserve(points.size());
  for (const auto& p : points) cloud.emplace_back(p.x(), p.y(), p.z());
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
  return cloud;
}

// PCL's reader trusts the header (and crashes on garbage), so check it first: the keys a PCD
// header must have, x/y/z fields, and for binary data a body as long as POINTS claims.
void check_pcd_header(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  std::map<std::string, std::vector<std::string>> header;
  std::size_t offset = 0;
  while (offset < text.size() && !header.contains("DATA")) {
    const std::size_t end = text.find('\n', offset);
    if (end == std::string::npos) break;
    std::istringstream line(text.substr(offset, end - offset));
    offset = end + 1;
    std::string key;
    line >> key;
    if (key.empty() || key[0] == '#') continue;
    auto& values = header[key];
    for (std::string v; line >> v;) values.push_back(v);
  }
  for (const char* key : {"FIELDS", "SIZE", "TYPE", "WIDTH", "HEIGHT", "POINTS", "DATA"}) {
    if (!header.contains(key) || header[key].empty())
      throw_file_error(path, std::string("not a PCD file (no ") + key + " line in the header)");
  }
  const auto& fields = header["FIELDS"];
  for (const char* axis : {"x", "y", "z"}) {
    if (std::find(fields.begin(), fields.end(), axis) == fields.end())
      throw_file_error(path, std::string("PCD file has no '") + axis + "' field");
  }
  if (header["SIZE"].size() != fields.size() || header["TYPE"].size() != fields.size())
    throw_file_error(path, "PCD header's FIELDS, SIZE and TYPE lines differ in length");
  std::size_t stride = 0, points = 0;
  try {
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::size_t count = header.contains("COUNT") && i < header["COUNT"].size()
                                    ? std::stoul(header["COUNT"][i])
                                    : 1;
      stride += std::stoul(header["SIZE"][i]) * count;
    }
    points = std::stoul(header["POINTS"][0]);
  } catch (const std::exception&) {
    throw_file_error(path, "PCD header has a bad SIZE, COUNT or POINTS value");
  }
  if (header["DATA"][0] == "binary" &&
      (text.size() - offset) / std::max<std::size_t>(stride, 1) < points)
    throw_file_error(
        path, "PCD header claims " + std::to_string(points) + " points, more than the file holds");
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
  const auto cloud = to_pcl(points);
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    if (pcl::io::savePCDFileBinary(tmp.string(), cloud) != 0)
      throw_file_error(path, "cannot write PCD");
  });
}

void write_ply(const std::vector<Eigen::Vector3f>& points, const std::filesystem::path& path) {
  const auto cloud = to_pcl(points);
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    if (pcl::io::savePLYFileBinary(tmp.string(), cloud) != 0)
      throw_file_error(path, "cannot write PLY");
  });
}

std::vector<Eigen::Vector3f> read_pcd(const std::filesystem::path& path) {
  check_pcd_header(path);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::PCDReader reader;
  if (reader.read(path.string(), cloud) != 0) throw_file_error(path, "not a readable PCD file");
  std::vector<Eigen::Vector3f> points;
  points.reserve(cloud.size());
  for (const auto& p : cloud) points.emplace_back(p.x, p.y, p.z);
  return points;
}

}  // namespace graspscope::render
