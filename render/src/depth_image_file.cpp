#include "graspscope/render/depth_image_file.hpp"

#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <string>

#include "graspscope/core/error.hpp"
#include "graspscope/core/npy.hpp"

namespace graspscope::render {

cv::Mat read_depth_image(const std::filesystem::path& path, const CameraIntrinsics& k,
                         std::string_view size_hint) {
  const NpyArray array = read_npy(path);
  if (array.type != NpyType::kFloat32 || array.shape.size() != 2)
    throw_file_error(path, "expected a float32 H x W depth image in metres");
  if (array.shape[0] != static_cast<std::size_t>(k.height) ||
      array.shape[1] != static_cast<std::size_t>(k.width))
    throw_file_error(path, std::string("the image is ")
                               .append(std::to_string(array.shape[1]))
                               .append(" x ")
                               .append(std::to_string(array.shape[0]))
                               .append(" pixels, the camera's ")
                               .append(std::to_string(k.width))
                               .append(" x ")
                               .append(std::to_string(k.height))
                               .append(" (")
                               .append(size_hint)
                               .append(")"));
  for (const float d : array.values<float>())
    if (std::isinf(d) || d < 0)
      throw_file_error(path, "depth values must be metres >= 0 (0 or NaN = no return)");
  cv::Mat depth(k.height, k.width, CV_32FC1);
  std::memcpy(depth.data, array.bytes.data(), array.bytes.size());
  cv::patchNaNs(depth, 0.0);
  return depth;
}

}  // namespace graspscope::render
