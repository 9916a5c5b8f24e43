#include "graspscope/core/npy.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

using testing::run_python;
using testing::ScratchDir;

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
  std::string fortran = good;
  fortran.replace(fortran.find("False"), 5, "True ");
  expect_error(fortran, "Fortran");
  std::string negative = good;
  negative.replace(negative.find("(2, 3)"), 6, "(2, -3)");
  expect_error(negative, "is not a non-negative integer");
  std::string fraction = good;
  fraction.replace(fraction.find("(2, 3)"), 6, "(2, 3.5)");
  expect_error(fraction, "is not a non-negative integer");
  std::string empty_descr = good;
  empty_descr.replace(empty_descr.find("'<f4'"), 5, "''   ");
  expect_error(empty_descr, "unsupported NPY dtype ''");
  std::string big_endian = good;
  big_endian.replace(big_endian.find("<f4"), 3, ">f4");
  expect_error(big_endian, "unsupported NPY dtype");
}

TEST(Npy, MissingFileIsAnError) { EXPECT_THROW(read_npy("/nonexistent/depth.npy"), Error); }

}  // namespace
}  // namespace graspscope
