#include "graspscope/render/depth_image_file.hpp"

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <string>

#include "graspscope/core/error.hpp"
#include "graspscope/core/npy.hpp"

namespace graspscope::render {
namespace {

// Rows and columns of an H x W, H x W x 1 or 1 x H x W image; 0 x 0 for any other shape.
std::pair<std::size_t, std::size_t> image_size(const std::vector<std::size_t>& shape) {
  if (shape.size() == 2) return {shape[0], shape[1]};
  if (shape.size() == 3 && shape[2] == 1) return {shape[0], shape[1]};
  if (shape.size() == 3 && shape[0] == 1) return {shape[1], shape[2]};
  return {0, 0};
}

}  // namespace

cv::Mat read_depth_image(const std::filesystem::path& path, const CameraIntrinsics& k,
                         std::string_view size_hint, double uint16_scale) {
  if (!std::isfinite(uint16_scale) || uint16_scale <= 0)
    throw Error("--depth-scale must be positive metres per unit, got " +
                std::to_string(uint16_scale));
  const NpyArray array = read_npy(path);
  const auto [rows, cols] = image_size(array.shape);
  const bool known_type = array.type == NpyType::kFloat32 || array.type == NpyType::kFloat64 ||
                          array.type == NpyType::kUint16;
  if (!known_type || rows == 0 || cols == 0)
    throw_file_error(path,
                     "expected a depth image of H x W, H x W x 1 or 1 x H x W float32 or float64 "
                     "metres, or uint16 in units of --depth-scale");
  if (rows != static_cast<std::size_t>(k.height) || cols != static_cast<std::size_t>(k.width))
    throw_file_error(path, std::string("the image is ")
                               .append(std::to_string(cols))
                               .append(" x ")
                               .append(std::to_string(rows))
                               .append(" pixels, the camera's ")
                               .append(std::to_string(k.width))
                               .append(" x ")
                               .append(std::to_string(k.height))
                               .append(" (")
                               .append(size_hint)
                               .append(")"));
  const double scale = array.type == NpyType::kUint16 ? uint16_scale : 1.0;
  const std::vector<double> values = npy_as_doubles(array);
  cv::Mat depth(k.height, k.width, CV_32FC1);
  auto* out = depth.ptr<float>();
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double d = values[i] * scale;
    if (std::isinf(d) || d < 0 || d > std::numeric_limits<float>::max())
      throw_file_error(path, "depth values must be metres >= 0 (0 or NaN = no return)");
    out[i] = std::isnan(d) ? 0.0f : static_cast<float>(d);
  }
  return depth;
}

}  // namespace graspscope::render
