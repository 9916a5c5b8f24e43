#include "graspscope/render/depth_image_file.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/input_bounds.hpp"
#include "graspscope/core/npy.hpp"
#include "grey_png.hpp"

namespace graspscope::render {
namespace {

// Rows and columns of an H x W, H x W x 1 or 1 x H x W image; 0 x 0 for any other shape.
std::pair<std::size_t, std::size_t> image_size(const std::vector<std::size_t>& shape) {
  if (shape.size() == 2) return {shape[0], shape[1]};
  if (shape.size() == 3 && shape[2] == 1) return {shape[0], shape[1]};
  if (shape.size() == 3 && shape[0] == 1) return {shape[1], shape[2]};
  return {0, 0};
}

std::string size_error(std::size_t cols, std::size_t rows, const CameraIntrinsics& k) {
  return "the image is " + std::to_string(cols) + " x " + std::to_string(rows) +
         " pixels, the camera's " + std::to_string(k.width) + " x " + std::to_string(k.height);
}

// The size in a PNG's IHDR, checked against the camera before the image is decoded, so that a
// header that claims a huge image allocates nothing.
void require_png_size(const std::filesystem::path& path, const CameraIntrinsics& k) {
  require_readable_file(path);
  std::ifstream in(path, std::ios::binary);
  unsigned char head[24] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  if (in.gcount() != sizeof head || std::memcmp(head, "\x89PNG\r\n\x1a\n", 8) != 0 ||
      std::memcmp(head + 12, "IHDR", 4) != 0)
    throw_file_error(path, "not a PNG image");
  auto big_endian = [&](int at) {
    return std::size_t{head[at]} << 24 | std::size_t{head[at + 1]} << 16 |
           std::size_t{head[at + 2]} << 8 | std::size_t{head[at + 3]};
  };
  const std::size_t cols = big_endian(16), rows = big_endian(20);
  if (rows != static_cast<std::size_t>(k.height) || cols != static_cast<std::size_t>(k.width))
    throw_file_error(path, size_error(cols, rows, k));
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
    throw_file_error(path, size_error(cols, rows, k) + " (" + std::string(size_hint) + ")");
  const double scale = array.type == NpyType::kUint16 ? uint16_scale : 1.0;
  const std::vector<double> values = npy_as_doubles(array);
  cv::Mat depth(k.height, k.width, CV_32FC1);
  auto* out = depth.ptr<float>();
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double d = values[i] * scale;
    if (std::isinf(d) || d < 0 || (d > 0 && d < kMinDepthMetres) || d > kMaxMetres) {
      std::ostringstream what;
      what << "depth " << d << " m at pixel (" << i % cols << ", " << i / cols
           << "): depths must be 0 or NaN (no return) or metres within [1e-4, 1000]";
      throw_file_error(path, what.str());
    }
    out[i] = std::isnan(d) ? 0.0f : static_cast<float>(d);
  }
  return depth;
}

cv::Mat read_mask_image(const std::filesystem::path& path, const CameraIntrinsics& k) {
  cv::Mat mask;
  if (path.extension() == ".png") {
    require_png_size(path, k);
    mask = read_grey_png(path, static_cast<std::size_t>(k.width) * k.height);
  } else {
    const NpyArray array = read_npy(path);
    const auto [rows, cols] = image_size(array.shape);
    const bool known_type = array.type == NpyType::kBool || array.type == NpyType::kUint8 ||
                            array.type == NpyType::kUint16 || array.type == NpyType::kInt32;
    if (!known_type || rows == 0 || cols == 0)
      throw_file_error(path,
                       "expected a mask of H x W bool, uint8, uint16 or int32 object ids (.npy) "
                       "or a grey .png");
    if (rows != static_cast<std::size_t>(k.height) || cols != static_cast<std::size_t>(k.width))
      throw_file_error(path, size_error(cols, rows, k));
    mask = cv::Mat(static_cast<int>(rows), static_cast<int>(cols), CV_16UC1);
    const std::vector<double> ids = npy_as_doubles(array);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] < 0 || ids[i] > 65535)
        throw_file_error(path, "mask ids must be 0..65535 (0 = no object), found " +
                                   std::to_string(static_cast<long long>(ids[i])));
      mask.ptr<std::uint16_t>()[i] = static_cast<std::uint16_t>(ids[i]);
    }
  }
  if (mask.rows != k.height || mask.cols != k.width)
    throw_file_error(path, size_error(mask.cols, mask.rows, k));
  return mask;
}

}  // namespace graspscope::render
