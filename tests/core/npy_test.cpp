#include "graspscope/core/npy.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

using testing::expect_file_error;
using testing::read_text;
using testing::run_python;
using testing::ScratchDir;
using testing::shell_quote;

TEST(Npy, NumpyReadsWhatWeWrite) {
  ScratchDir dir;
  const std::vector<float> depth = {0.5f, 0.25f, -1.0f, 3.5f, 0.0f, 1e-7f};
  write_npy(dir / "a.npy", make_npy(NpyType::kFloat32, {2, 3}, depth.data()));
  const std::vector<std::uint16_t> ids = {0, 1, 65535, 7};
  write_npy(dir / "b.npy", make_npy(NpyType::kUint16, {4}, ids.data()));
  const auto result = run_python(R"(
import sys, numpy as np
a = np.load(sys.argv[1]); b = np.load(sys.argv[2])
assert a.dtype == np.float32 and a.shape == (2, 3), (a.dtype, a.shape)
assert np.array_equal(a, np.array([[0.5, 0.25, -1.0], [3.5, 0.0, 1e-7]], dtype=np.float32))
assert b.dtype == np.uint16 and b.shape == (4,) and list(b) == [0, 1, 65535, 7]
print("ok")
)",
                                 (dir / "a.npy").string() + " " + (dir / "b.npy").string());
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out, "ok\n");
}

TEST(Npy, ReadsWhatNumpyWrites) {
  ScratchDir dir;
  const auto result = run_python(R"(
import sys, numpy as np
np.save(sys.argv[1] + "/f8.npy", np.arange(24, dtype=np.float64).reshape(2, 3, 4) / 8)
np.save(sys.argv[1] + "/u1.npy", np.array([[1, 2], [3, 250]], dtype=np.uint8))
np.save(sys.argv[1] + "/i8.npy", np.array([-5, 9], dtype=np.int64))
np.save(sys.argv[1] + "/b1.npy", np.array([True, False, True]))
np.save(sys.argv[1] + "/empty.npy", np.zeros((0, 3), dtype=np.float32))
)",
                                 dir.path().string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const NpyArray f8 = read_npy(dir / "f8.npy");
  EXPECT_EQ(f8.type, NpyType::kFloat64);
  EXPECT_EQ(f8.shape, (std::vector<std::size_t>{2, 3, 4}));
  EXPECT_DOUBLE_EQ(f8.values<double>()[23], 23.0 / 8);
  const NpyArray u1 = read_npy(dir / "u1.npy");
  EXPECT_EQ(u1.type, NpyType::kUint8);
  EXPECT_EQ(u1.values<std::uint8_t>()[3], 250);
  EXPECT_EQ(read_npy(dir / "i8.npy").values<std::int64_t>()[0], -5);
  EXPECT_EQ(read_npy(dir / "b1.npy").type, NpyType::kBool);
  EXPECT_EQ(read_npy(dir / "empty.npy").element_count(), 0u);
}

TEST(Npy, RoundTripKeepsBytes) {
  const std::vector<std::int32_t> values = {1, -2, 3, 2147483647};
  const NpyArray array = make_npy(NpyType::kInt32, {2, 2}, values.data());
  const std::string bytes = encode_npy(array);
  EXPECT_EQ(bytes.size() % 64, 16u);  // header padded to 64 bytes, then 16 data bytes
  const NpyArray back = decode_npy(bytes, "memory");
  EXPECT_EQ(back.shape, array.shape);
  EXPECT_EQ(back.bytes, array.bytes);
}

void expect_error(const std::string& bytes, const std::string& fragment) {
  try {
    decode_npy(bytes, "x.npy");
    FAIL() << "no error for " << fragment;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("x.npy: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Npy, BadFilesAreErrorsNamingTheFile) {
  const std::vector<float> values(6, 1.0f);
  const std::string good = encode_npy(make_npy(NpyType::kFloat32, {2, 3}, values.data()));
  expect_error("", "not an NPY file");
  expect_error("random bytes, not numpy at all", "not an NPY file");
  expect_error(good.substr(0, good.size() - 4), "data bytes");  // truncated data
  expect_error(good.substr(0, 20), "truncated NPY header");
  std::string huge = good;
  const auto pos = huge.find("(2, 3)");
  huge.replace(pos, 6, "(999999, 99999)");
  expect_error(huge, "claims shape (999999, 99999)");
  std::string negative = good;
  negative.replace(negative.find("(2, 3)"), 6, "(2, -3)");
  expect_error(negative, "is not a non-negative integer");
  std::string fraction = good;
  fraction.replace(fraction.find("(2, 3)"), 6, "(2, 3.5)");
  expect_error(fraction, "is not a non-negative integer");
  std::string empty_descr = good;
  empty_descr.replace(empty_descr.find("'<f4'"), 5, "''   ");
  expect_error(empty_descr, "unsupported NPY dtype ''");
  std::string complex = good;
  complex.replace(complex.find("<f4"), 3, "<c8");
  expect_error(complex, "unsupported NPY dtype '<c8' (complex numbers)");
}

TEST(Npy, MissingFileIsAnError) { EXPECT_THROW(read_npy("/nonexistent/depth.npy"), Error); }

// A version 1.0 file with the given header dict and data bytes.
std::string npy_with_header(const std::string& dict, const std::string& data) {
  std::string header = dict + "\n";
  std::string out = "\x93NUMPY";
  out.push_back('\x01');
  out.push_back('\x00');
  out.push_back(static_cast<char>(header.size() & 0xff));
  out.push_back(static_cast<char>(header.size() >> 8));
  return out + header + data;
}

TEST(Npy, MalformedHeadersAreErrorsNamingTheReason) {
  const std::vector<float> values(6, 1.0f);
  const std::string good = encode_npy(make_npy(NpyType::kFloat32, {2, 3}, values.data()));
  std::string version = good;
  version[6] = '\x04';
  expect_error(version, "unsupported NPY version 4.0");
  version = good;
  version[7] = '\x01';
  expect_error(version, "unsupported NPY version 1.1");
  std::string unclosed = good;
  unclosed[unclosed.find('}')] = ' ';
  expect_error(unclosed, "malformed NPY header");
  std::string key = good;
  key.replace(key.find("'shape'"), 7, "'shapE'");
  expect_error(key, "unexpected key 'shapE'");
  std::string order = good;
  order.replace(order.find("False"), 5, "Maybe");
  expect_error(order, "'fortran_order' is neither True nor False");
  std::string list = good;
  list.replace(list.find("(2, 3)"), 6, "[2, 3]");
  expect_error(list, "'shape' is not a tuple");
  std::string number = good;
  number.replace(number.find("'<f4'"), 5, "12345");
  expect_error(number, "'descr' is not a string");
  expect_error(npy_with_header("{'descr': '<f4", ""), "malformed NPY header: unterminated string");
  expect_error(npy_with_header("('<f4', False, (1,))", "abcd"), "malformed NPY header: not a dict");
  expect_error(npy_with_header("{'descr': '<f4', 'shape': (1,), }", "abcd"), "no 'fortran_order'");
  expect_error(
      npy_with_header("{'descr': " + std::string(40, '(') + std::string(40, ')') + "}", ""),
      "nested too deeply");
  expect_error(npy_with_header("{'descr': '<i8', 'fortran_order': False, 'shape': (2,), }",
                               std::string(12, '\0')),
               "claims shape (2,) of <i8 (16 data bytes) but the file holds 12 data bytes");
}

TEST(Npy, ByteOrderMarksAndFortranOrder) {
  // '=' is the machine's order (little here), '|' on a one-byte type means "does not apply".
  const NpyArray native =
      decode_npy(npy_with_header("{'descr': '=i2', 'fortran_order': False, 'shape': (2,), }",
                                 std::string("\x01\x00\xff\xff", 4)),
                 "native.npy");
  EXPECT_EQ(native.type, NpyType::kInt16);
  EXPECT_EQ(native.values<std::int16_t>()[0], 1);
  EXPECT_EQ(native.values<std::int16_t>()[1], -1);
  const NpyArray bytes = decode_npy(
      npy_with_header("{'descr': '>u1', 'fortran_order': False, 'shape': (2,), }", "\x07\x09"),
      "bytes.npy");
  EXPECT_EQ(bytes.type, NpyType::kUint8);
  EXPECT_EQ(bytes.values<std::uint8_t>()[1], 9);
  // A 2 x 3 big-endian Fortran array [[0, 1, 2], [3, 4, 5]] is stored column by column:
  // 0 3 1 4 2 5.
  std::string data;
  for (int v : {0, 3, 1, 4, 2, 5}) data += std::string("\0\0\0", 3) + static_cast<char>(v);
  const NpyArray fortran = decode_npy(
      npy_with_header("{'descr': '>i4', 'fortran_order': True, 'shape': (2, 3), }", data),
      "fortran.npy");
  EXPECT_EQ(fortran.shape, (std::vector<std::size_t>{2, 3}));
  const auto c_order = fortran.values<std::int32_t>();
  EXPECT_EQ(std::vector<std::int32_t>(c_order.begin(), c_order.end()),
            (std::vector<std::int32_t>{0, 1, 2, 3, 4, 5}));
}

TEST(Npy, Float16ConvertsExactly) {
  const std::vector<std::uint16_t> bits = {0x0000, 0x8000, 0x0001, 0x03ff, 0x0400, 0x3c00,
                                           0xc000, 0x7bff, 0x3555, 0x7c00, 0xfc00, 0x7e00};
  const std::vector<double> want = {0.0,
                                    -0.0,
                                    std::ldexp(1.0, -24),  // the smallest subnormal
                                    std::ldexp(1023.0, -24),
                                    std::ldexp(1.0, -14),  // the smallest normal
                                    1.0,
                                    -2.0,
                                    65504.0,
                                    std::ldexp(0x155 + 1024, -12),  // 0.333251953125
                                    INFINITY,
                                    -INFINITY,
                                    NAN};
  const std::vector<double> got =
      npy_as_doubles(make_npy(NpyType::kFloat16, {bits.size()}, bits.data()));
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i + 1 < want.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got[i]), std::bit_cast<std::uint64_t>(want[i]))
        << "bits 0x" << std::hex << bits[i] << ": " << got[i] << " != " << want[i];
  }
  EXPECT_TRUE(std::isnan(got.back()));
}

TEST(Npy, AsDoublesConvertsEveryType) {
  const std::vector<std::int8_t> i1 = {-128, 127};
  EXPECT_EQ(npy_as_doubles(make_npy(NpyType::kInt8, {2}, i1.data())),
            (std::vector<double>{-128, 127}));
  const std::vector<std::uint64_t> u8 = {0, 1ull << 53};
  EXPECT_EQ(npy_as_doubles(make_npy(NpyType::kUint64, {2}, u8.data())),
            (std::vector<double>{0, 9007199254740992.0}));
  const std::vector<std::uint8_t> b1 = {1, 0, 1};
  EXPECT_EQ(npy_as_doubles(make_npy(NpyType::kBool, {3}, b1.data())),
            (std::vector<double>{1, 0, 1}));
  const std::vector<float> f4 = {0.1f};
  EXPECT_EQ(npy_as_doubles(make_npy(NpyType::kFloat32, {}, f4.data())),
            (std::vector<double>{static_cast<double>(0.1f)}));
}

TEST(Npy, NumpyReadsTheNewTypesWeWrite) {
  ScratchDir dir;
  const std::vector<std::int8_t> i1 = {-128, 0, 127};
  write_npy(dir / "i1.npy", make_npy(NpyType::kInt8, {3}, i1.data()));
  const std::vector<std::int16_t> i2 = {-32768, 32767};
  write_npy(dir / "i2.npy", make_npy(NpyType::kInt16, {2}, i2.data()));
  const std::vector<std::uint64_t> u8 = {0, 18446744073709551615ull};
  write_npy(dir / "u8.npy", make_npy(NpyType::kUint64, {2}, u8.data()));
  const std::vector<std::uint16_t> f2 = {0x3c00, 0x0001, 0x7c00};
  write_npy(dir / "f2.npy", make_npy(NpyType::kFloat16, {3}, f2.data()));
  const auto result = run_python(R"(
import sys, numpy as np
d = sys.argv[1]
a = np.load(d + "/i1.npy"); assert a.dtype == np.int8 and list(a) == [-128, 0, 127], a
a = np.load(d + "/i2.npy"); assert a.dtype == np.int16 and list(a) == [-32768, 32767], a
a = np.load(d + "/u8.npy"); assert a.dtype == np.uint64 and list(a) == [0, 2**64 - 1], a
a = np.load(d + "/f2.npy"); assert a.dtype == np.float16, a.dtype
assert a[0] == 1 and a[1] == np.finfo(np.float16).smallest_subnormal and np.isposinf(a[2]), a
print("ok")
)",
                                 shell_quote(dir.path().string()));
  EXPECT_EQ(result.out, "ok\n") << result.err;
}

// numpy writes every dtype in either byte order, C and Fortran order (1-D, 2-D, 3-D, empty,
// scalar) and format versions 1.0, 2.0 and 3.0; beside each NAME.npy it writes NAME.raw (the
// same values as little-endian C-order bytes) and NAME.f8.npy (the values as float64), and a
// manifest line "NAME VERSION WRITTEN_DESCR LITTLE_DESCR FORTRAN DIMS...".
constexpr char kWriteEveryFlavour[] = R"(
import sys, numpy as np
out = sys.argv[1]
rng = np.random.default_rng(7)

def values(code, n):
    dt = np.dtype(code)
    if dt.kind == "b":
        return rng.random(n) < 0.5
    if dt.kind in "iu":
        info = np.iinfo(dt)
        v = rng.integers(info.min, info.max, size=n, dtype=dt, endpoint=True)
        v[:2] = [info.min, info.max][:n]
        return v
    f = np.finfo(dt)
    v = (rng.standard_normal(n) * 100).astype(dt)
    special = [1.5, -0.0, np.inf, -np.inf, np.nan, f.max, f.tiny, f.smallest_subnormal]
    v[:min(n, 8)] = special[:n]
    return v

manifest = []
def emit(name, a, version=None):
    path = f"{out}/{name}.npy"
    if version is None:
        np.save(path, a)
    else:
        with open(path, "wb") as f:
            np.lib.format.write_array(f, a, version=version)
    np.ascontiguousarray(a).astype(a.dtype.newbyteorder("<")).tofile(f"{out}/{name}.raw")
    np.save(f"{out}/{name}.f8.npy", np.ascontiguousarray(a, dtype="<f8"))
    fortran = a.ndim > 1 and a.flags.f_contiguous and not a.flags.c_contiguous
    with open(path, "rb") as f:
        major = f.read(8)[6]
    manifest.append(" ".join([name, str(major), a.dtype.str, a.dtype.newbyteorder("<").str,
                              str(int(fortran))] + [str(d) for d in a.shape]))

layouts = {"c1": ((60,), "C"), "c3": ((3, 4, 5), "C"), "f2": ((6, 10), "F"),
           "f3": ((3, 4, 5), "F"), "empty": ((2, 0, 3), "C"), "scalar": ((), "C")}
codes = ["b1", "i1", "i2", "i4", "i8", "u1", "u2", "u4", "u8", "f2", "f4", "f8"]
for code in codes:
    for order in ("|" if code.endswith("1") else "<>"):
        for layout, (shape, memory) in layouts.items():
            a = values(code, int(np.prod(shape))).astype(order + code).reshape(shape)
            if memory == "F":
                a = np.asfortranarray(a)
            emit(f"{code}_{'be' if order == '>' else 'le'}_{layout}", a)
for version in [(2, 0), (3, 0)]:
    v = version[0]
    emit(f"v{v}_f4_be_f3", np.asfortranarray(values("f4", 24).astype(">f4").reshape(2, 3, 4)),
         version)
    emit(f"v{v}_i2_le_c1", values("i2", 7).astype("<i2"), version)
    emit(f"v{v}_u8_be_f2", np.asfortranarray(values("u8", 12).astype(">u8").reshape(4, 3)),
         version)
    emit(f"v{v}_b1_c3", values("b1", 8).reshape(2, 2, 2), version)
with open(f"{out}/manifest.txt", "w") as f:
    f.write("\n".join(manifest) + "\n")
)";

struct Flavour {
  std::string name;
  int version = 0;
  std::string written_descr, little_descr;
  bool fortran = false;
  std::vector<std::size_t> shape;
};

std::vector<Flavour> read_manifest(const std::filesystem::path& path) {
  std::vector<Flavour> flavours;
  std::istringstream lines(read_text(path));
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    Flavour f;
    int fortran = 0;
    fields >> f.name >> f.version >> f.written_descr >> f.little_descr >> fortran;
    f.fortran = fortran != 0;
    for (std::size_t d; fields >> d;) f.shape.push_back(d);
    flavours.push_back(f);
  }
  return flavours;
}

TEST(Npy, ReadsEveryFlavourNumpyWrites) {
  ScratchDir dir;
  const auto result = run_python(kWriteEveryFlavour, shell_quote(dir.path().string()));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::vector<Flavour> flavours = read_manifest(dir / "manifest.txt");
  // 3 one-byte dtypes, 9 multi-byte ones in both orders; 6 layouts each; 4 arrays in each of
  // versions 2.0 and 3.0.
  ASSERT_EQ(flavours.size(), (3 + 9 * 2) * 6 + 8u);
  int big_endian = 0, fortran = 0, versions[4] = {0, 0, 0, 0};
  for (const Flavour& f : flavours) {
    SCOPED_TRACE(f.name + " (" + f.written_descr + ")");
    const std::string file = read_text(dir / (f.name + ".npy"));
    ASSERT_GT(file.size(), 8u);
    ASSERT_GE(f.version, 1);
    ASSERT_LE(f.version, 3);
    ++versions[f.version];
    EXPECT_NE(file.find("'descr': '" + f.written_descr + "'"), std::string::npos);
    EXPECT_EQ(file.find("'fortran_order': True") != std::string::npos, f.fortran);
    big_endian += f.written_descr[0] == '>';
    fortran += f.fortran;

    const NpyArray array = read_npy(dir / (f.name + ".npy"));
    EXPECT_EQ(npy_descr(array.type), f.little_descr);
    EXPECT_EQ(array.shape, f.shape);
    EXPECT_TRUE(std::string(array.bytes.begin(), array.bytes.end()) ==
                read_text(dir / (f.name + ".raw")))
        << "the bytes are not numpy's little-endian C-order bytes";

    const std::vector<double> got = npy_as_doubles(array);
    const NpyArray want = read_npy(dir / (f.name + ".f8.npy"));
    ASSERT_EQ(got.size(), want.element_count());
    std::size_t mismatches = 0;
    std::string first;
    for (std::size_t i = 0; i < got.size(); ++i) {
      const double w = want.values<double>()[i];
      const bool same =
          std::isnan(w) ? std::isnan(got[i])
                        : std::bit_cast<std::uint64_t>(got[i]) == std::bit_cast<std::uint64_t>(w);
      if (!same && mismatches++ == 0) {
        first = "element " + std::to_string(i) + ": " + std::to_string(got[i]) +
                " != " + std::to_string(w);
      }
    }
    EXPECT_EQ(mismatches, 0u) << "first: " << first;
  }
  EXPECT_EQ(big_endian, 9 * 6 + 4);
  EXPECT_EQ(fortran, (3 + 9 * 2) * 2 + 4);
  EXPECT_EQ(versions[2], 4);
  EXPECT_EQ(versions[3], 4);
}

TEST(Npy, UnsupportedDtypesAreErrorsNamingTheReason) {
  ScratchDir dir;
  const auto result = run_python(R"(
import sys, numpy as np
d = sys.argv[1]
np.save(d + "/complex.npy", np.array([1 + 2j]))
np.save(d + "/record.npy", np.zeros(3, dtype=[("a", "<f4"), ("b", "<i4")]))
np.save(d + "/object.npy", np.array([1, "a"], dtype=object))
np.save(d + "/unicode.npy", np.array(["ab", "c"]))
np.save(d + "/bytes.npy", np.array([b"ab"]))
np.save(d + "/datetime.npy", np.array(["2020-01-01"], dtype="M8[D]"))
np.save(d + "/timedelta.npy", np.array([1], dtype="m8[s]"))
np.save(d + "/longdouble.npy", np.array([1.0], dtype=np.longdouble))
np.save(d + "/void.npy", np.zeros(2, dtype="V4"))
)",
                                 shell_quote(dir.path().string()));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"complex", "unsupported NPY dtype '<c16' (complex numbers)"},
      {"record", "unsupported NPY dtype: a structured array"},
      {"object", "unsupported NPY dtype '|O' (Python objects)"},
      {"unicode", "unsupported NPY dtype '<U2' (unicode strings)"},
      {"bytes", "unsupported NPY dtype '|S2' (byte strings)"},
      {"datetime", "(datetimes)"},
      {"timedelta", "(timedeltas)"},
      {"longdouble", "(extended-precision floats)"},
      {"void", "unsupported NPY dtype '|V4'"},
  };
  for (const auto& [name, reason] : cases) {
    const auto path = dir / (name + ".npy");
    expect_file_error([&] { read_npy(path); }, path, reason);
  }
  // A file shorter than its header claims.
  const std::vector<double> values = {1.0, 2.0};
  write_npy(dir / "f8.npy", make_npy(NpyType::kFloat64, {2}, values.data()));
  const std::string f8 = read_text(dir / "f8.npy");
  testing::write_text(dir / "short.npy", f8.substr(0, f8.size() - 3));
  expect_file_error([&] { read_npy(dir / "short.npy"); }, dir / "short.npy",
                    "claims shape (2,) of <f8 (16 data bytes) but the file holds 13 data bytes");
}

TEST(Npy, RepeatedHeaderKeysAreErrors) {
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (1,), 'shape': (2,), }";
  header += std::string(117 - header.size(), ' ') + "\n";
  std::string bytes = std::string("\x93NUMPY\x01\x00", 8) + static_cast<char>(header.size()) +
                      std::string(1, '\0') + header + std::string(16, '\0');
  try {
    decode_npy(bytes, "twice.npy");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "twice.npy: malformed NPY header: the key 'shape' appears twice"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace graspscope
