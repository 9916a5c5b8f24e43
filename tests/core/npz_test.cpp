#include "graspscope/core/npz.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "graspscope/core/error.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

TEST(Npz, NumpyReadsWhatWeWriteAndBack) {
  testing::ScratchDir dir;
  std::vector<float> images(2 * 3 * 3, 0.0f);
  for (std::size_t i = 0; i < images.size(); ++i) images[i] = 0.5f + 0.01f * static_cast<float>(i);
  const std::vector<std::uint32_t> labels = {7, 4000000000u};
  write_npz(dir / "a.npz", {{"arr_0", make_npy(NpyType::kFloat32, {2, 3, 3, 1}, images.data())},
                            {"labels", make_npy(NpyType::kUint32, {2}, labels.data())}});
  const auto result = testing::run_python(R"(
import sys, zipfile, numpy as np
z = np.load(sys.argv[1])
assert sorted(z.files) == ["arr_0", "labels"], z.files
a = z["arr_0"]
assert a.dtype == np.float32 and a.shape == (2, 3, 3, 1)
assert np.array_equal(a.ravel(), (0.5 + 0.01 * np.arange(18, dtype=np.float32)).astype(np.float32))
assert z["labels"].dtype == np.uint32 and list(z["labels"]) == [7, 4000000000]
members = zipfile.ZipFile(sys.argv[1]).infolist()
assert all(i.compress_type == zipfile.ZIP_DEFLATED for i in members)
assert all(i.date_time == (1980, 1, 1, 0, 0, 0) for i in members), [i.date_time for i in members]
np.savez_compressed(sys.argv[2], arr_0=np.arange(6, dtype=np.uint8).reshape(2, 3))
print("ok")
)",
                                          testing::shell_quote((dir / "a.npz").string()) + " " +
                                              testing::shell_quote((dir / "b.npz").string()));
  ASSERT_EQ(result.out, "ok\n") << result.err;
  const NpzEntries back = read_npz(dir / "b.npz");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].first, "arr_0");
  EXPECT_EQ(back[0].second.type, NpyType::kUint8);
  EXPECT_EQ(back[0].second.values<std::uint8_t>()[5], 5);
  // The same arrays give the same bytes.
  write_npz(dir / "c.npz", {{"labels", make_npy(NpyType::kUint32, {2}, labels.data())}});
  write_npz(dir / "d.npz", {{"labels", make_npy(NpyType::kUint32, {2}, labels.data())}});
  EXPECT_EQ(testing::read_text(dir / "c.npz"), testing::read_text(dir / "d.npz"));
}

TEST(Npz, BadArchivesAreErrorsNamingTheFile) {
  testing::ScratchDir dir;
  testing::write_text(dir / "text.npz", "not a zip at all");
  testing::expect_file_error([&] { read_npz(dir / "text.npz"); }, dir / "text.npz", "not a zip");
  const std::vector<float> values(1000, 1.0f);
  write_npz(dir / "full.npz", {{"arr_0", make_npy(NpyType::kFloat32, {1000}, values.data())}},
            false);
  const std::string bytes = testing::read_text(dir / "full.npz");
  testing::write_text(dir / "cut.npz", bytes.substr(0, bytes.size() / 2));
  testing::expect_file_error([&] { read_npz(dir / "cut.npz"); }, dir / "cut.npz", "truncated");
  testing::write_text(dir / "tail.npz", bytes.substr(0, bytes.size() - 10));
  testing::expect_file_error([&] { read_npz(dir / "tail.npz"); }, dir / "tail.npz", "truncated");
  testing::write_text(dir / "empty.npz", "");
  testing::expect_file_error([&] { read_npz(dir / "empty.npz"); }, dir / "empty.npz", "not a zip");
  // A damaged byte inside a member's data: the CRC check catches it, stored or deflated.
  for (const bool compressed : {false, true}) {
    std::vector<float> ramp(1000);
    for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = static_cast<float>(i);
    const auto path = dir / (compressed ? "flip_deflated.npz" : "flip_stored.npz");
    write_npz(path, {{"arr_0", make_npy(NpyType::kFloat32, {1000}, ramp.data())}}, compressed);
    std::string damaged = testing::read_text(path);
    damaged[damaged.size() / 3] ^= 0x55;
    testing::write_text(path, damaged);
    testing::expect_file_error([&] { read_npz(path); }, path, "arr_0");
  }
  testing::expect_file_error([&] { read_npz(dir / "missing.npz"); }, dir / "missing.npz",
                             "no such file");
}

// np.savez stores its members, np.savez_compressed deflates them; both are read back, with
// several arrays of different dtypes, byte orders and memory orders.
TEST(Npz, ReadsStoredAndDeflatedArchivesNumpyWrites) {
  testing::ScratchDir dir;
  const auto result = testing::run_python(R"(
import sys, zipfile, numpy as np
d = sys.argv[1]
arrays = dict(quality=np.arange(12, dtype="<f8").reshape(3, 4) / 4,
              labels=np.array([3, -1, 7], dtype=">i4"),
              ids=np.asfortranarray(np.arange(6, dtype=np.uint16).reshape(2, 3)),
              flags=np.array([True, False]),
              big=np.arange(100000, dtype=np.float32) * 0.5,
              none=np.zeros((0, 2), dtype=np.float32))
np.savez(d + "/stored.npz", np.array([9, 8], dtype=np.int8), **arrays)
np.savez_compressed(d + "/deflated.npz", np.array([9, 8], dtype=np.int8), **arrays)
np.savez(d + "/nothing.npz")
for name, kind in [("stored", zipfile.ZIP_STORED), ("deflated", zipfile.ZIP_DEFLATED)]:
    members = zipfile.ZipFile(d + "/" + name + ".npz").infolist()
    assert len(members) == 7 and all(m.compress_type == kind for m in members), name
print("ok")
)",
                                          testing::shell_quote(dir.path().string()));
  ASSERT_EQ(result.out, "ok\n") << result.err;
  EXPECT_TRUE(read_npz(dir / "nothing.npz").empty());
  for (const std::string name : {"stored", "deflated"}) {
    SCOPED_TRACE(name);
    const NpzEntries entries = read_npz(dir / (name + ".npz"));
    std::vector<std::string> names;
    for (const auto& entry : entries) names.push_back(entry.first);
    // np.savez names positional arrays arr_0, ... after the named ones.
    EXPECT_EQ(names, (std::vector<std::string>{"quality", "labels", "ids", "flags", "big", "none",
                                               "arr_0"}));
    ASSERT_EQ(entries.size(), 7u);
    const NpyArray& quality = entries[0].second;
    EXPECT_EQ(quality.shape, (std::vector<std::size_t>{3, 4}));
    EXPECT_DOUBLE_EQ(quality.values<double>()[11], 11.0 / 4);
    EXPECT_EQ(entries[1].second.type, NpyType::kInt32);
    EXPECT_EQ(npy_as_doubles(entries[1].second), (std::vector<double>{3, -1, 7}));
    EXPECT_EQ(npy_as_doubles(entries[2].second), (std::vector<double>{0, 1, 2, 3, 4, 5}));
    EXPECT_EQ(entries[3].second.type, NpyType::kBool);
    EXPECT_EQ(npy_as_doubles(entries[3].second), (std::vector<double>{1, 0}));
    const std::vector<double> big = npy_as_doubles(entries[4].second);
    ASSERT_EQ(big.size(), 100000u);
    bool ramp = true;
    for (std::size_t i = 0; i < big.size(); ++i)
      ramp = ramp && big[i] == 0.5 * static_cast<double>(i);
    EXPECT_TRUE(ramp);
    EXPECT_EQ(entries[5].second.shape, (std::vector<std::size_t>{0, 2}));
    EXPECT_EQ(entries[6].second.type, NpyType::kInt8);
    EXPECT_EQ(npy_as_doubles(entries[6].second), (std::vector<double>{9, 8}));
  }
}

}  // namespace
}  // namespace graspscope
