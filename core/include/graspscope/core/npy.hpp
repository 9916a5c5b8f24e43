// NPY arrays (numpy's .npy format). The reader takes every numeric file numpy writes: format
// versions 1.0, 2.0 and 3.0, either byte order, C or Fortran order, bool, int8-64, uint8-64 and
// float16-64; decoded arrays always hold little-endian, C-order bytes. The writer writes version
// 1.0, C order, little endian, readable by numpy.load.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "graspscope/core/export.hpp"

namespace graspscope {

// The element types, in the order they were added.
enum class NpyType {
  kFloat32,
  kFloat64,
  kUint8,
  kUint16,
  kUint32,
  kInt32,
  kInt64,
  kBool,
  kInt8,
  kInt16,
  kUint64,
  kFloat16,  // IEEE 754 half precision; values<std::uint16_t>() gives the raw bits
};

struct GRASPSCOPE_CORE_API NpyArray {
  NpyType type = NpyType::kFloat32;
  std::vector<std::size_t> shape;   // C order; empty shape = a scalar
  std::vector<std::uint8_t> bytes;  // little endian, C order

  std::size_t element_count() const;
  template <typename T>
  std::span<const T> values() const {
    return {reinterpret_cast<const T*>(bytes.data()), bytes.size() / sizeof(T)};
  }
};

GRASPSCOPE_CORE_API std::size_t npy_type_size(NpyType type);
GRASPSCOPE_CORE_API std::string_view npy_descr(NpyType type);  // "<f4", "|u1", ...

// Builds an array from contiguous values; sizeof(T) must match type.
GRASPSCOPE_CORE_API NpyArray make_npy(NpyType type, std::vector<std::size_t> shape,
                                      const void* data);

// The values converted to double, in C order (element_count() of them). float16 converts exactly
// (subnormals, infinities and NaN included); int64 and uint64 beyond 2^53 round to nearest.
GRASPSCOPE_CORE_API std::vector<double> npy_as_doubles(const NpyArray& array);

GRASPSCOPE_CORE_API std::string encode_npy(const NpyArray& array);
// source names the file or archive member in error messages: "SOURCE: what". Errors for a
// malformed header, an unsupported version or dtype (complex, strings, objects, structured, ...)
// and a data size that does not match the header's shape.
GRASPSCOPE_CORE_API NpyArray decode_npy(std::string_view bytes, const std::string& source);

GRASPSCOPE_CORE_API void write_npy(const std::filesystem::path& path, const NpyArray& array);
// Writes contiguous values without copying them first (for images written every frame).
GRASPSCOPE_CORE_API void write_npy(const std::filesystem::path& path, NpyType type,
                                   const std::vector<std::size_t>& shape, const void* data);
GRASPSCOPE_CORE_API NpyArray read_npy(const std::filesystem::path& path);

}  // namespace graspscope
