// depth.npy files read for a camera: NaN as no return (0), and the errors naming the file for
// another dtype, another size (with what sets the size) and depths that are not metres.
#include "graspscope/render/depth_image_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "graspscope/core/error.hpp"
#include "graspscope/core/npy.hpp"
#include "test_support.hpp"

namespace graspscope::render {
namespace {

CameraIntrinsics camera(int width, int height) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  return k;
}

void write_depth(const std::filesystem::path& path, std::vector<float> values, int w, int h) {
  write_npy(path,
            make_npy(NpyType::kFloat32, {static_cast<std::size_t>(h), static_cast<std::size_t>(w)},
                     values.data()));
}

TEST(DepthImageFile, ReadsMetresWithNanAsNoReturn) {
  testing::ScratchDir dir;
  write_depth(dir / "d.npy", {0.5f, std::nanf(""), 0.0f, 0.75f, 1.0f, 2.5f}, 3, 2);
  const cv::Mat depth = read_depth_image(dir / "d.npy", camera(3, 2), "hint");
  ASSERT_EQ(depth.type(), CV_32FC1);
  ASSERT_EQ(depth.rows, 2);
  ASSERT_EQ(depth.cols, 3);
  EXPECT_EQ(depth.at<float>(0, 0), 0.5f);
  EXPECT_EQ(depth.at<float>(0, 1), 0.0f);
  EXPECT_EQ(depth.at<float>(1, 0), 0.75f);
  EXPECT_EQ(depth.at<float>(1, 2), 2.5f);
}

TEST(DepthImageFile, WrongTypeSizeOrValuesAreErrorsNamingTheFile) {
  testing::ScratchDir dir;
  const std::vector<std::int32_t> ints(6, 500);
  write_npy(dir / "i32.npy", make_npy(NpyType::kInt32, {2, 3}, ints.data()));
  testing::expect_file_error([&] { read_depth_image(dir / "i32.npy", camera(3, 2), "h"); },
                             dir / "i32.npy",
                             "expected a depth image of H x W, H x W x 1 or 1 x H x W float32 or "
                             "float64 metres, or uint16 in units of --depth-scale");
  const std::vector<float> rgb(18, 0.5f);
  write_npy(dir / "rgb.npy", make_npy(NpyType::kFloat32, {2, 3, 3}, rgb.data()));
  EXPECT_THROW(read_depth_image(dir / "rgb.npy", camera(3, 2), "h"), Error);
  write_depth(dir / "small.npy", std::vector<float>(6, 0.5f), 3, 2);
  testing::expect_file_error(
      [&] { read_depth_image(dir / "small.npy", camera(4, 2), "give --width"); }, dir / "small.npy",
      "the image is 3 x 2 pixels, the camera's 4 x 2 (give --width)");
  // Negative, infinite, below 0.1 mm (1e-30 m crashed the sampler) or beyond 1 km.
  for (const float bad : {-0.1f, std::numeric_limits<float>::infinity(), 1e-30f, 5e-5f, 2e3f}) {
    write_depth(dir / "bad.npy", {0.5f, bad, 0.5f, 0.5f, 0.5f, 0.5f}, 3, 2);
    testing::expect_file_error([&] { read_depth_image(dir / "bad.npy", camera(3, 2), "h"); },
                               dir / "bad.npy",
                               "at pixel (1, 0): depths must be 0 or NaN (no return) or metres "
                               "within [1e-4, 1000]");
  }
}

// autolab_core's DepthImage.save writes H x W x 1; other tools 1 x H x W, float64, or uint16
// millimetres: numpy writes each, and every one reads back as the same metres.
TEST(DepthImageFile, ReadsTheLayoutsAndTypesTheFieldStores) {
  testing::ScratchDir dir;
  const auto make = testing::run_python(R"(
import sys, numpy as np
d = np.array([[0.5, np.nan, 0.0], [0.75, 1.0, 2.5]], dtype=np.float32)
out = sys.argv[1]
np.save(out + "/hw1.npy", d[:, :, None])
np.save(out + "/1hw.npy", d[None, :, :])
np.save(out + "/f64.npy", d.astype(np.float64))
np.save(out + "/u16.npy", np.nan_to_num(d * 1000).astype(np.uint16))
np.save(out + "/u16_tenth.npy", np.nan_to_num(d * 10000).astype(np.uint16))
)",
                                        testing::quoted(dir.path()));
  ASSERT_EQ(make.exit_code, 0) << make.err;
  const std::vector<float> metres = {0.5f, 0.0f, 0.0f, 0.75f, 1.0f, 2.5f};
  for (const auto& [file, scale] :
       std::vector<std::pair<std::string, double>>{{"hw1.npy", kUint16DepthScale},
                                                   {"1hw.npy", kUint16DepthScale},
                                                   {"f64.npy", kUint16DepthScale},
                                                   {"u16.npy", kUint16DepthScale},
                                                   {"u16_tenth.npy", 0.0001}}) {
    const cv::Mat depth = read_depth_image(dir / file, camera(3, 2), "h", scale);
    ASSERT_EQ(depth.type(), CV_32FC1) << file;
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(depth.at<float>(i / 3, i % 3), metres[i], 1e-6) << file << " " << i;
  }
  EXPECT_THROW(read_depth_image(dir / "u16.npy", camera(3, 2), "h", 0.0), Error);
}

// gqcnn's segmasks: a grey PNG (written here with Python's zlib alone) or ids in a .npy.
TEST(DepthImageFile, MasksFromPngAndNpy) {
  testing::ScratchDir dir;
  const auto make = testing::run_python(R"(
import sys, struct, zlib, numpy as np
out = sys.argv[1]
rows = [bytes([0, 0, 255, 0]), bytes([0, 255, 255, 0])]  # filter byte 0, then 3 pixels
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 3, 2, 8, 0, 0, 0, 0))
png += chunk(b"IDAT", zlib.compress(b"".join(rows))) + chunk(b"IEND", b"")
open(out + "/m.png", "wb").write(png)
np.save(out + "/m.npy", np.array([[0, 3, 0], [7, 0, 2]], dtype=np.int32))
np.save(out + "/neg.npy", np.array([[0, -1, 0], [0, 0, 0]], dtype=np.int32))
)",
                                        testing::quoted(dir.path()));
  ASSERT_EQ(make.exit_code, 0) << make.err;
  const cv::Mat png = read_mask_image(dir / "m.png", camera(3, 2));
  ASSERT_EQ(png.type(), CV_16UC1);
  EXPECT_EQ(png.at<std::uint16_t>(0, 1), 255);
  EXPECT_EQ(png.at<std::uint16_t>(0, 0), 0);
  EXPECT_EQ(png.at<std::uint16_t>(1, 2), 0);
  const cv::Mat ids = read_mask_image(dir / "m.npy", camera(3, 2));
  EXPECT_EQ(ids.at<std::uint16_t>(1, 0), 7);
  EXPECT_EQ(ids.at<std::uint16_t>(1, 2), 2);
  testing::expect_file_error([&] { read_mask_image(dir / "m.npy", camera(4, 2)); }, dir / "m.npy",
                             "the image is 3 x 2 pixels, the camera's 4 x 2");
  testing::expect_file_error([&] { read_mask_image(dir / "neg.npy", camera(3, 2)); },
                             dir / "neg.npy", "mask ids must be 0..65535");
}

// Grey PNGs of every kind a mask tool writes, made here from the PNG specification with Python's
// zlib alone: 16-bit ids, 1-bit, Adam7-interlaced; colour, damaged and truncated files refused.
TEST(DepthImageFile, GreyPngMasksOfEveryBitDepthAndInterlace) {
  testing::ScratchDir dir;
  const auto make = testing::run_python(R"(
import sys, struct, zlib
out = sys.argv[1]
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
def png(width, height, depth, colour, rows, interlace=0):
    head = struct.pack(">IIBBBBB", width, height, depth, colour, 0, 0, interlace)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", head) + chunk(b"IDAT", zlib.compress(rows))
            + chunk(b"IEND", b""))
def pack(values, depth):  # one row of pixel values, filter byte 0 first
    if depth == 16:
        return b"\0" + b"".join(struct.pack(">H", v) for v in values)
    bits = "".join(format(v, "0%db" % depth) for v in values)
    bits += "0" * (-len(bits) % 8)
    return b"\0" + bytes(int(bits[i:i + 8], 2) for i in range(0, len(bits), 8))
ids = [[0, 300, 65535], [1, 0, 4097]]
open(out + "/m16.png", "wb").write(png(3, 2, 16, 0, b"".join(pack(r, 16) for r in ids)))
open(out + "/m1.png", "wb").write(png(3, 2, 1, 0, pack([1, 0, 1], 1) + pack([0, 1, 0], 1)))
grey = [[10, 20, 30], [40, 50, 60]]
passes = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2),
          (0, 1, 1, 2)]  # Adam7: x0, y0, dx, dy
data = b""
for x0, y0, dx, dy in passes:
    for y in range(y0, 2, dy):
        row = [grey[y][x] for x in range(x0, 3, dx)]
        if row:
            data += pack(row, 8)
open(out + "/mi.png", "wb").write(png(3, 2, 8, 0, data, interlace=1))
open(out + "/rgb.png", "wb").write(png(3, 2, 8, 2, b"".join(b"\0" + bytes(9) for _ in range(2))))
whole = png(3, 2, 16, 0, b"".join(pack(r, 16) for r in ids))
open(out + "/cut.png", "wb").write(whole[:len(whole) - 20])
crc = bytearray(whole)
crc[41] ^= 0xFF  # inside the IDAT: its CRC no longer holds
open(out + "/crc.png", "wb").write(bytes(crc))
stream = bytearray(zlib.compress(b"".join(pack(r, 16) for r in ids)))
stream[0] ^= 0xFF  # not a zlib stream, in a chunk whose CRC holds
head = struct.pack(">IIBBBBB", 3, 2, 16, 0, 0, 0, 0)
open(out + "/bad.png", "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", head) +
                                   chunk(b"IDAT", bytes(stream)) + chunk(b"IEND", b""))
)",
                                        testing::quoted(dir.path()));
  ASSERT_EQ(make.exit_code, 0) << make.err;
  const cv::Mat m16 = read_mask_image(dir / "m16.png", camera(3, 2));
  ASSERT_EQ(m16.type(), CV_16UC1);
  const std::uint16_t ids[2][3] = {{0, 300, 65535}, {1, 0, 4097}};
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(m16.at<std::uint16_t>(r, c), ids[r][c]) << r << c;
  const cv::Mat m1 = read_mask_image(dir / "m1.png", camera(3, 2));
  EXPECT_EQ(m1.at<std::uint16_t>(0, 0), 255);
  EXPECT_EQ(m1.at<std::uint16_t>(0, 1), 0);
  EXPECT_EQ(m1.at<std::uint16_t>(1, 1), 255);
  const cv::Mat mi = read_mask_image(dir / "mi.png", camera(3, 2));
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(mi.at<std::uint16_t>(r, c), 10 * (3 * r + c + 1));
  testing::expect_file_error([&] { read_mask_image(dir / "rgb.png", camera(3, 2)); },
                             dir / "rgb.png", "expected a grey PNG");
  testing::expect_file_error([&] { read_mask_image(dir / "cut.png", camera(3, 2)); },
                             dir / "cut.png", "not a readable PNG image");
  testing::expect_file_error([&] { read_mask_image(dir / "crc.png", camera(3, 2)); },
                             dir / "crc.png", "not a readable PNG image");
  testing::expect_file_error([&] { read_mask_image(dir / "bad.png", camera(3, 2)); },
                             dir / "bad.png", "not a readable PNG image");
}

}  // namespace
}  // namespace graspscope::render
