#include "graspscope/core/npz.hpp"

#include <gtest/gtest.h>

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
  EXPECT_THROW(read_npz(dir / "cut.npz"), Error);
  testing::expect_file_error([&] { read_npz(dir / "missing.npz"); }, dir / "missing.npz",
                             "no such file");
}

}  // namespace
}  // namespace graspscope
