#include "graspscope/sessions/datapoint_image.hpp"

#include <cstring>
#include <string>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {
namespace {

template <typename T>
float element(const NpyArray& a, std::size_t index) {
  T v;
  std::memcpy(&v, a.bytes.data() + index * sizeof(T), sizeof(T));
  return static_cast<float>(v);
}

float element_as_float(const NpyArray& a, std::size_t index, const std::string& source) {
  switch (a.type) {
    case NpyType::kFloat32:
      return element<float>(a, index);
    case NpyType::kFloat64:
      return element<double>(a, index);
    case NpyType::kUint8:
      return element<std::uint8_t>(a, index);
    case NpyType::kUint16:
      return element<std::uint16_t>(a, index);
    case NpyType::kUint32:
      return element<std::uint32_t>(a, index);
    case NpyType::kInt32:
      return element<std::int32_t>(a, index);
    case NpyType::kInt64:
      return element<std::int64_t>(a, index);
    case NpyType::kBool:
      return element<std::uint8_t>(a, index);
    case NpyType::kInt8:
      return element<std::int8_t>(a, index);
    case NpyType::kInt16:
      return element<std::int16_t>(a, index);
    case NpyType::kUint64:
      return element<std::uint64_t>(a, index);
    case NpyType::kFloat16:
      break;
  }
  throw Error(source + ": float16 images are not shown");
}

}  // namespace

cv::Mat datapoint_image(const NpyArray& field, std::size_t row, const std::string& source) {
  if (field.shape.size() < 3 || field.shape[1] == 0 || field.shape[2] == 0)
    throw Error(source + ": an image field has N x H x W (x C) values, not " +
                std::to_string(field.shape.size()) + " dimensions");
  if (row >= field.shape[0])
    throw Error(source + ": no row " + std::to_string(row) + " in " +
                std::to_string(field.shape[0]));
  const int h = static_cast<int>(field.shape[1]), w = static_cast<int>(field.shape[2]);
  std::size_t channels = 1;
  for (std::size_t d = 3; d < field.shape.size(); ++d) channels *= field.shape[d];
  const std::size_t base = row * static_cast<std::size_t>(h * w) * channels;
  cv::Mat image(h, w, CV_32FC1);
  for (int p = 0; p < h * w; ++p)
    image.at<float>(p / w, p % w) = element_as_float(field, base + p * channels, source);
  return image;
}

}  // namespace graspscope::sessions
