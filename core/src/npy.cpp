#include "graspscope/core/npy.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <utility>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicSize = 6;

struct TypeInfo {
  NpyType type;
  const char* descr;  // as written: little endian, or '|' where byte order does not apply
  char kind;          // numpy's kind character: b, i, u, f
  std::size_t size;
};

constexpr TypeInfo kTypes[] = {
    {NpyType::kFloat32, "<f4", 'f', 4}, {NpyType::kFloat64, "<f8", 'f', 8},
    {NpyType::kUint8, "|u1", 'u', 1},   {NpyType::kUint16, "<u2", 'u', 2},
    {NpyType::kUint32, "<u4", 'u', 4},  {NpyType::kInt32, "<i4", 'i', 4},
    {NpyType::kInt64, "<i8", 'i', 8},   {NpyType::kBool, "|b1", 'b', 1},
    {NpyType::kInt8, "|i1", 'i', 1},    {NpyType::kInt16, "<i2", 'i', 2},
    {NpyType::kUint64, "<u8", 'u', 8},  {NpyType::kFloat16, "<f2", 'f', 2},
};

constexpr char kSupportedTypes[] = "bool, int8-int64, uint8-uint64 or float16-float64";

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

template <typename T>
void append_as_doubles(const std::vector<std::uint8_t>& bytes, std::vector<double>& out) {
  const std::size_t n = bytes.size() / sizeof(T);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t little[sizeof(T)];
    std::memcpy(little, bytes.data() + i * sizeof(T), sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(little, little + sizeof(T));
    T value;
    std::memcpy(&value, little, sizeof(T));
    out.push_back(static_cast<double>(value));
  }
}

double half_to_double(std::uint16_t bits) {
  const int exponent = (bits >> 10) & 0x1f;
  const int mantissa = bits & 0x3ff;
  double magnitude = 0.0;
  if (exponent == 0) {
    magnitude = std::ldexp(mantissa, -24);  // zero or subnormal: mantissa * 2^-14 * 2^-10
  } else if (exponent == 0x1f) {
    magnitude = mantissa == 0 ? std::numeric_limits<double>::infinity()
                              : std::numeric_limits<double>::quiet_NaN();
  } else {
    magnitude = std::ldexp(mantissa + 1024, exponent - 25);  // (1 + m / 2^10) * 2^(e - 15)
  }
  return (bits & 0x8000) != 0 ? -magnitude : magnitude;
}

}  // namespace

std::vector<double> npy_as_doubles(const NpyArray& array) {
  GS_CHECK(array.bytes.size() == array.element_count() * npy_type_size(array.type),
           "NPY byte count does not match its shape");
  std::vector<double> out;
  out.reserve(array.element_count());
  switch (array.type) {
    case NpyType::kFloat32:
      append_as_doubles<float>(array.bytes, out);
      break;
    case NpyType::kFloat64:
      append_as_doubles<double>(array.bytes, out);
      break;
    case NpyType::kUint8:
      append_as_doubles<std::uint8_t>(array.bytes, out);
      break;
    case NpyType::kUint16:
      append_as_doubles<std::uint16_t>(array.bytes, out);
      break;
    case NpyType::kUint32:
      append_as_doubles<std::uint32_t>(array.bytes, out);
      break;
    case NpyType::kUint64:
      append_as_doubles<std::uint64_t>(array.bytes, out);
      break;
    case NpyType::kInt8:
      append_as_doubles<std::int8_t>(array.bytes, out);
      break;
    case NpyType::kInt16:
      append_as_doubles<std::int16_t>(array.bytes, out);
      break;
    case NpyType::kInt32:
      append_as_doubles<std::int32_t>(array.bytes, out);
      break;
    case NpyType::kInt64:
      append_as_doubles<std::int64_t>(array.bytes, out);
      break;
    case NpyType::kBool:
      for (std::uint8_t b : array.bytes) out.push_back(b != 0 ? 1.0 : 0.0);
      break;
    case NpyType::kFloat16:
      for (std::size_t i = 0; i + 1 < array.bytes.size(); i += 2) {
        out.push_back(
            half_to_double(static_cast<std::uint16_t>(array.bytes[i] | array.bytes[i + 1] << 8)));
      }
      break;
  }
  return out;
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

// The header is a Python dict literal, "{'descr': '<f8', 'fortran_order': False, 'shape': (3,),
// }". It is parsed, not evaluated: strings, bare words (True, 12, -3, 3.5), tuples, lists and
// dicts, so that a structured dtype (a list) is recognised and reported by name.
struct Literal {
  enum class Kind { kString, kWord, kTuple, kList, kDict };
  Kind kind = Kind::kWord;
  std::string text;               // kString, kWord
  std::vector<Literal> items;     // kTuple, kList; dict values
  std::vector<std::string> keys;  // kDict: items[i] belongs to keys[i]
  const Literal* find(const std::string& key) const {
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] == key) return &items[i];
    }
    return nullptr;
  }
};

class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  Literal parse() {
    Literal value = parse_value(0);
    skip_space();
    if (pos_ != text_.size()) fail("unexpected text after the dict");
    return value;
  }

 private:
  static constexpr int kMaxDepth = 16;

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(source_ + ": malformed NPY header: " + what + " at header byte " +
                std::to_string(pos_));
  }

  void skip_space() {
    while (pos_ < text_.size() &&
           (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' ||
            text_[pos_] == '\r' || text_[pos_] == '\0')) {
      ++pos_;
    }
  }

  bool consume(char c) {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }

  Literal parse_value(int depth) {
    if (depth > kMaxDepth) fail("nested too deeply");
    skip_space();
    if (pos_ >= text_.size()) fail("unexpected end");
    const char c = text_[pos_];
    if (c == '\'' || c == '"') return parse_string();
    if (c == '(') return parse_sequence(Literal::Kind::kTuple, ')', depth);
    if (c == '[') return parse_sequence(Literal::Kind::kList, ']', depth);
    if (c == '{') return parse_dict(depth);
    Literal word;
    while (pos_ < text_.size() &&
           std::string_view(" \t\r\n,:()[]{}'\"").find(text_[pos_]) == std::string_view::npos) {
      word.text.push_back(text_[pos_++]);
    }
    if (word.text.empty()) fail(std::string("unexpected '") + c + "'");
    return word;
  }

  Literal parse_string() {
    const char quote = text_[pos_++];
    Literal value;
    value.kind = Literal::Kind::kString;
    while (true) {
      if (pos_ >= text_.size()) fail("unterminated string");
      const char c = text_[pos_++];
      if (c == quote) break;
      if (c == '\\') {
        if (pos_ >= text_.size()) fail("unterminated string");
        value.text.push_back(text_[pos_++]);
      } else {
        value.text.push_back(c);
      }
    }
    return value;
  }

  // "(a, b)", "(a,)", "()", and lists alike.
  Literal parse_sequence(Literal::Kind kind, char close, int depth) {
    ++pos_;
    Literal value;
    value.kind = kind;
    while (!consume(close)) {
      value.items.push_back(parse_value(depth + 1));
      if (!consume(',')) {
        if (!consume(close)) fail(std::string("expected ',' or '") + close + "'");
        break;
      }
    }
    return value;
  }

  Literal parse_dict(int depth) {
    ++pos_;
    Literal value;
    value.kind = Literal::Kind::kDict;
    while (!consume('}')) {
      const Literal key = parse_value(depth + 1);
      if (key.kind != Literal::Kind::kString) fail("a dict key is not a string");
      if (!consume(':')) fail("expected ':' after '" + key.text + "'");
      // Python keeps the last of a repeated key, a reader that stops at the first the first:
      // the file means two things.
      if (value.find(key.text) != nullptr) fail("the key '" + key.text + "' appears twice");
      value.keys.push_back(key.text);
      value.items.push_back(parse_value(depth + 1));
      if (!consume(',')) {
        if (!consume('}')) fail("expected ',' or '}'");
        break;
      }
    }
    return value;
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
};

// Why a dtype numpy can write is not one we read, by numpy's kind character.
std::string unsupported_kind(char kind) {
  switch (kind) {
    case 'c':
      return "complex numbers";
    case 'S':
    case 'a':
      return "byte strings";
    case 'U':
      return "unicode strings";
    case 'O':
      return "Python objects";
    case 'V':
      return "raw or structured records";
    case 'M':
      return "datetimes";
    case 'm':
      return "timedeltas";
    case 'f':
      return "extended-precision floats";
    default:
      return "";
  }
}

struct Dtype {
  const TypeInfo* type = nullptr;
  bool big_endian = false;
};

Dtype parse_descr(const std::string& descr, const std::string& source) {
  auto unsupported = [&](const std::string& why) {
    throw Error(source + ": unsupported NPY dtype '" + descr + "'" +
                (why.empty() ? "" : " (" + why + ")") + "; expected " + kSupportedTypes);
  };
  std::string_view rest = descr;
  // '|' means byte order does not apply (one-byte types); numpy reads it, like '=' or no order
  // character, as the machine's own order.
  bool big = std::endian::native == std::endian::big;
  if (!rest.empty() && std::string_view("<>|=").find(rest[0]) != std::string_view::npos) {
    if (rest[0] == '<') big = false;
    if (rest[0] == '>') big = true;
    rest.remove_prefix(1);
  }
  if (rest.empty()) unsupported("");
  const char kind = rest[0];
  const std::string_view digits = rest.substr(1);
  std::size_t size = 0;
  const bool sized = !digits.empty() && digits.size() <= 3 &&
                     digits.find_first_not_of("0123456789") == std::string_view::npos;
  if (sized) size = std::stoul(std::string(digits));
  for (const auto& t : kTypes) {
    if (sized && t.kind == kind && t.size == size) return {&t, big && size > 1};
  }
  unsupported(unsupported_kind(kind));
  return {};
}

std::vector<std::size_t> parse_shape(const Literal& shape, const std::string& source) {
  auto fail = [&](const std::string& what) { throw Error(source + ": " + what); };
  if (shape.kind != Literal::Kind::kTuple) fail("NPY header 'shape' is not a tuple");
  std::vector<std::size_t> dims;
  for (const Literal& item : shape.items) {
    std::string digits = item.text;
    // Python 2 wrote long integers with an L suffix: "(3L, 4L)".
    if (digits.size() > 1 && (digits.back() == 'L' || digits.back() == 'l')) digits.pop_back();
    if (item.kind != Literal::Kind::kWord || digits.empty() ||
        digits.find_first_not_of("0123456789") != std::string::npos) {
      fail("NPY shape dimension '" + item.text + "' is not a non-negative integer");
    }
    if (digits.size() > 15) fail("NPY shape dimension too large: " + digits);
    dims.push_back(std::stoull(digits));
  }
  return dims;
}

void swap_bytes(std::vector<std::uint8_t>& bytes, std::size_t size) {
  for (std::size_t i = 0; i + size <= bytes.size(); i += size) {
    std::reverse(bytes.begin() + static_cast<std::ptrdiff_t>(i),
                 bytes.begin() + static_cast<std::ptrdiff_t>(i + size));
  }
}

// Fortran order varies the first index fastest; walks the elements in that order and puts each
// where C order (last index fastest) wants it.
std::vector<std::uint8_t> fortran_to_c(const std::vector<std::uint8_t>& bytes,
                                       const std::vector<std::size_t>& shape, std::size_t size) {
  const std::size_t rank = shape.size();
  std::vector<std::size_t> c_stride(rank, size);
  for (std::size_t k = rank; k-- > 1;) c_stride[k - 1] = c_stride[k] * shape[k];
  std::vector<std::uint8_t> out(bytes.size());
  std::vector<std::size_t> index(rank, 0);
  std::size_t target = 0;
  for (std::size_t source = 0; source < bytes.size(); source += size) {
    std::memcpy(out.data() + target, bytes.data() + source, size);
    for (std::size_t k = 0; k < rank; ++k) {
      target += c_stride[k];
      if (++index[k] < shape[k]) break;
      target -= c_stride[k] * shape[k];
      index[k] = 0;
    }
  }
  return out;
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
  auto fail = [&](const std::string& what) { throw Error(source + ": " + what); };
  if (bytes.size() < kMagicSize + 4 || bytes.substr(0, kMagicSize) != std::string_view(kMagic, 6)) {
    fail("not an NPY file (missing the \\x93NUMPY magic)");
  }
  const auto major = static_cast<unsigned char>(bytes[6]);
  const auto minor = static_cast<unsigned char>(bytes[7]);
  // 1.0: a 2-byte header length; 2.0: 4 bytes; 3.0: 4 bytes and a utf8 (not latin1) header,
  // which only matters for structured field names, not read here.
  std::size_t header_len = 0;
  std::size_t offset = 0;
  if (major == 1 && minor == 0) {
    header_len = static_cast<unsigned char>(bytes[8]) | static_cast<unsigned char>(bytes[9]) << 8;
    offset = 10;
  } else if ((major == 2 || major == 3) && minor == 0) {
    if (bytes.size() < 12) fail("truncated NPY header");
    for (int i = 0; i < 4; ++i) {
      header_len |= static_cast<std::size_t>(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
    }
    offset = 12;
  } else {
    fail("unsupported NPY version " + std::to_string(major) + "." + std::to_string(minor) +
         " (expected 1.0, 2.0 or 3.0)");
  }
  if (header_len > bytes.size() - offset) fail("truncated NPY header");
  const Literal header = HeaderParser(bytes.substr(offset, header_len), source).parse();
  if (header.kind != Literal::Kind::kDict) fail("malformed NPY header: not a dict");
  for (const std::string& key : header.keys) {
    if (key != "descr" && key != "fortran_order" && key != "shape")
      fail("NPY header has an unexpected key '" + key + "'");
  }

  const Literal* descr = header.find("descr");
  if (descr == nullptr) fail("NPY header has no 'descr'");
  if (descr->kind == Literal::Kind::kList)
    fail("unsupported NPY dtype: a structured array (named fields); expected " +
         std::string(kSupportedTypes));
  if (descr->kind != Literal::Kind::kString) fail("NPY header 'descr' is not a string");
  const Dtype dtype = parse_descr(descr->text, source);

  const Literal* order = header.find("fortran_order");
  if (order == nullptr) fail("NPY header has no 'fortran_order'");
  if (order->kind != Literal::Kind::kWord || (order->text != "True" && order->text != "False"))
    fail("NPY header 'fortran_order' is neither True nor False");
  const bool fortran = order->text == "True";

  const Literal* shape = header.find("shape");
  if (shape == nullptr) fail("NPY header has no 'shape'");
  NpyArray array;
  array.type = dtype.type->type;
  array.shape = parse_shape(*shape, source);

  const std::size_t elem = dtype.type->size;
  std::size_t count = 1;
  bool overflow = false;
  for (std::size_t d : array.shape) {
    if (d != 0 && count > std::numeric_limits<std::size_t>::max() / elem / d) overflow = true;
    count *= d;
  }
  const std::size_t data_size = bytes.size() - offset - header_len;
  if (overflow || count * elem != data_size) {
    fail("NPY header claims shape " + shape_text(array.shape) + " of " + descr->text +
         (overflow ? "" : " (" + std::to_string(count * elem) + " data bytes)") +
         " but the file holds " + std::to_string(data_size) + " data bytes");
  }
  const auto* begin = reinterpret_cast<const std::uint8_t*>(bytes.data() + offset + header_len);
  array.bytes.assign(begin, begin + data_size);
  if (dtype.big_endian) swap_bytes(array.bytes, elem);
  if (fortran && array.shape.size() > 1) array.bytes = fortran_to_c(array.bytes, array.shape, elem);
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
    if (!out) throw_file_run_error(path, "write failed (disk full?)");
  });
}

NpyArray read_npy(const std::filesystem::path& path) {
  return decode_npy(read_file(path), path.string());
}

}  // namespace graspscope
