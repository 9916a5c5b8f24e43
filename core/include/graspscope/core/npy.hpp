// NPY arrays (numpy's .npy format, version 1.0/2.0), readable by numpy.load: C order, little
// endian, the dtypes the toolkit uses.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace graspscope {

enum class NpyType { kFloat32, kFloat64, kUint8, kUint16, kUint32, kInt32, kInt64, kBool };

struct NpyArray {
  NpyType type = NpyType::kFloat32;
  std::vector<std::size_t> shape;   // C order; empty shape = a scalar
  std::vector<std::uint8_t> bytes;  // little endian, C order

  std::size_t element_count() const;
  template <typename T>
  std::span<const T> values() const {
    return {reinterpret_cast<const T*>(bytes.data()), bytes.size() / sizeof(T)};
  }
};

std::size_t npy_type_size(NpyType type);
std::string_view npy_descr(NpyType type);  // "<f4", "|u1", ...

// Builds an array from contiguous values; sizeof(T) must match type.
NpyArray make_npy(NpyType type, std::vector<std::size_t> shape, const void* data);

std::string encode_npy(const NpyArray& array);
// source names the file or archive member in error messages.
NpyArray decode_npy(std::string_view bytes, const std::string& source);

void write_npy(const std::filesystem::path& path, const NpyArray& array);
// Writes contiguous values without copying them first (for images written every frame).
void write_npy(const std::filesystem::path& path, NpyType type,
               const std::vector<std::size_t>& shape, const void* data);
NpyArray read_npy(const std::filesystem::path& path);

}  // namespace graspscope
