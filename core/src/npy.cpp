#include "graspscope/core/npy.hpp"

#include <cstring>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicSize = 6;

struct TypeInfo {
  NpyType type;
  const char* descr;
  std::size_t size;
};

constexpr TypeInfo kTypes[] = {
    {NpyType::kFloat32, "<f4", 4}, {NpyType::kFloat64, "<f8", 8}, {NpyType::kUint8, "|u1", 1},
    {NpyType::kUint16, "<u2", 2},  {NpyType::kUint32, "<u4", 4},  {NpyType::kInt32, "<i4", 4},
    {NpyType::kInt64, "<i8", 8},   {NpyType::kBool, "|b1", 1},
};

const TypeInfo& info(NpyType type) {
  for (const auto& t : kTypes) {
    if (t.type == type) return t;
  }
  GS_CHECK(false, "unknown NpyType");
}

std::string shape_text(const std::vector<std::size_t>& shape) {
  std::string text = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    text += std::to_string(shape[i]);
    if (shape.size() == 1 || i + 1 < shape.size()) text += ",";
    if (i + 1 < shape.size()) text += " ";
  }
  return text + ")";
}

}  // namespace

std::size_t npy_type_size(NpyType type) { return info(type).size; }
std::string_view npy_descr(NpyType type) { return info(type).descr; }

std::size_t NpyArray::element_count() const {
  std::size_t count = 1;
  for (std::size_t d : shape) count *= d;
  return count;
}

NpyArray make_npy(NpyType type, std::vector<std::size_t> shape, const void* data) {
  NpyArray array;
  array.type = type;
  array.shape = std::move(shape);
  array.bytes.resize(array.element_count() * npy_type_size(type));
  if (!array.bytes.empty()) std::memcpy(array.bytes.data(), data, array.bytes.size());
  return array;
}

namespace {

// Magic, version 1.0, header length and the header dict, padded so the data starts at a multiple
// of 64 bytes.
std::string npy_preamble(NpyType type, const std::vector<std::size_t>& shape) {
  std::string header = "{'descr': '" + std::string(npy_descr(type)) +
                       "', 'fortran_order': False, 'shape': " + shape_text(shape) + ", }";
  const std::size_t preamble = kMagicSize + 2 + 2;
  std::size_t total = preamble + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header.push_back('\n');
  GS_CHECK(header.size() <= std::numeric_limits<std::uint16_t>::max(), "NPY header too long");

  std::string out(kMagic, kMagicSize);
  out.push_back('\x01');
  out.push_back('\x00');
  out.push_back(static_cast<char>(header.size() & 0xff));
  out.push_back(static_cast<char>(header.size() >> 8));
  return out + header;
}

}  // namespace

std::string encode_npy(const NpyArray& array) {
  GS_CHECK(array.bytes.size() == array.element_count() * npy_type_size(array.type),
           "NPY byte count does not match its shape");
  std::string out = npy_preamble(array.type, array.shape);
  out.append(reinterpret_cast<const char*>(array.bytes.data()), array.bytes.size());
  return out;
}

NpyArray decode_npy(std::string_view bytes, const std::string& source) {
  auto fail = [&](const std::string& what) -> void { throw Error(source + ": " + what); };
  if (bytes.size() < kMagicSize + 4 || bytes.substr(0, kMagicSize) != std::string_view(kMagic, 6)) {
    fail("not an NPY file (missing the \\x93NUMPY magic)");
  }
  const auto major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_len = 0;
  std::size_t offset = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) | static_cast<unsigned char>(bytes[9]) << 8;
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) fail("truncated NPY header");
    for (int i = 0; i < 4; ++i) {
      header_len |= static_cast<std::size_t>(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
    }
    offset = 12;
  } else {
    fail("unsupported NPY version " + std::to_string(major));
  }
  if (offset + header_len > bytes.size()) fail("truncated NPY header");
  const std::string header(bytes.substr(offset, header_len));

  static const std::regex descr_re(R"('descr'\s*:\s*'([^']*)')");
  static const std::regex order_re(R"('fortran_order'\s*:\s*(True|False))");
  static const std::regex shape_re(R"('shape'\s*:\s*\(([^)]*)\))");
  std::smatch m;
  NpyArray array;
  if (!std::regex_search(header, m, descr_re)) fail("NPY header has no 'descr'");
  const std::string descr = m[1];
  bool known = false;
  for (const auto& t : kTypes) {
    // One-byte types have no byte order: '|u1', '<u1' and '>u1' are the same.
    if (descr == t.descr ||
        (t.size == 1 && descr.size() == 3 && descr.substr(1) == std::string(t.descr).substr(1))) {
      array.type = t.type;
      known = true;
    }
  }
  if (!known) fail("unsupported NPY dtype '" + descr + "' (expected little-endian numbers)");
  if (!std::regex_search(header, m, order_re)) fail("NPY header has no 'fortran_order'");
  if (m[1] == "True") fail("Fortran-ordered NPY arrays are not supported (save with C order)");
  if (!std::regex_search(header, m, shape_re)) fail("NPY header has no 'shape'");
  // The shape is a tuple of non-negative integers: "()", "(5,)", "(480, 640)".
  std::stringstream dims{std::string(m[1])};
  std::size_t count = 1;
  for (std::string item; std::getline(dims, item, ',');) {
    const auto first = item.find_first_not_of(' '), last = item.find_last_not_of(' ');
    if (first == std::string::npos) {
      if (dims.eof()) break;  // the trailing comma of "(5,)"
      fail("NPY shape has an empty dimension");
    }
    const std::string digits = item.substr(first, last - first + 1);
    if (digits.find_first_not_of("0123456789") != std::string::npos)
      fail("NPY shape dimension '" + digits + "' is not a non-negative integer");
    if (digits.size() > 15) fail("NPY shape dimension too large: " + digits);
    const std::size_t d = std::stoull(digits);
    array.shape.push_back(d);
    if (d != 0 && count > std::numeric_limits<std::size_t>::max() / d) fail("NPY shape overflows");
    count *= d;
  }
  const std::size_t data_size = bytes.size() - offset - header_len;
  const std::size_t elem = npy_type_size(array.type);
  if (count > data_size / elem || count * elem != data_size) {
    fail("NPY header claims shape " + shape_text(array.shape) + " of " + std::string(descr) +
         " but the file holds " + std::to_string(data_size) + " data bytes");
  }
  const auto* begin = reinterpret_cast<const std::uint8_t*>(bytes.data() + offset + header_len);
  array.bytes.assign(begin, begin + data_size);
  return array;
}

void write_npy(const std::filesystem::path& path, const NpyArray& array) {
  write_file_atomically(path, encode_npy(array));
}

void write_npy(const std::filesystem::path& path, NpyType type,
               const std::vector<std::size_t>& shape, const void* data) {
  const std::size_t count = NpyArray{type, shape, {}}.element_count();
  const std::string preamble = npy_preamble(type, shape);
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(preamble.data(), static_cast<std::streamsize>(preamble.size()));
    out.write(static_cast<const char*>(data),
              static_cast<std::streamsize>(count * npy_type_size(type)));
    out.close();
    if (!out) throw_file_error(path, "write failed (disk full?)");
  });
}

NpyArray read_npy(const std::filesystem::path& path) {
  return decode_npy(read_file(path), path.string());
}

}  // namespace graspscope
