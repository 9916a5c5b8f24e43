// PNG files as the toolkit writes them (its own run-length deflate under the Up filter), decoded
// independently by Python's zlib and NumPy and compared pixel for pixel: noise with no runs,
// long runs of one value, byte frequencies skewed enough that Huffman's code would be longer
// than deflate's 15 bits, and the smallest image.
#include "graspscope/overlays/png_file.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "graspscope/core/npy.hpp"
#include "test_support.hpp"

namespace graspscope::overlays {
namespace {

using testing::ScratchDir;

// Decodes PNG with zlib and undoes each row's filter (any of the five), then compares the RGB
// pixels with the H x W x 3 array in RGB.npy. Prints "same", or what differs; and the IDAT size.
constexpr char kDecodeAndCompare[] = R"(
import struct, sys, zlib
import numpy as np
png, expected = open(sys.argv[1], 'rb').read(), np.load(sys.argv[2])
assert png[:8] == b'\x89PNG\r\n\x1a\n'
i, idat = 8, b''
while i < len(png):
    n, = struct.unpack('>I', png[i:i + 4])
    kind, data = png[i + 4:i + 8], png[i + 8:i + 8 + n]
    if kind == b'IHDR':
        w, h, depth, colour = struct.unpack('>IIBB', data[:10])
        assert (depth, colour) == (8, 2), (depth, colour)
    if kind == b'IDAT':
        idat += data
    i += 12 + n
raw = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(h, 3 * w + 1)
rows, prior = [], np.zeros(3 * w, np.int64)
for r in range(h):
    kind, line = raw[r, 0], raw[r, 1:].astype(np.int64)
    out = np.zeros(3 * w, np.int64)
    for x in range(3 * w):
        a = out[x - 3] if x >= 3 else 0
        b = prior[x]
        c = prior[x - 3] if x >= 3 else 0
        p = a + b - c
        pred = [0, a, b, (a + b) // 2,
                a if abs(p - a) <= abs(p - b) and abs(p - a) <= abs(p - c)
                else (b if abs(p - b) <= abs(p - c) else c)][kind]
        out[x] = (line[x] + pred) % 256
    rows.append(out)
    prior = out
got = np.array(rows, np.uint8).reshape(h, w, 3)
print('same' if got.shape == expected.shape and (got == expected).all()
      else 'differs at %s' % (np.argwhere(got != expected)[:3].tolist(),))
print('idat', len(idat))
)";

// Writes image (8-bit BGR) as PNG and its pixels as RGB.npy; returns the checker's output.
std::string write_and_decode(const cv::Mat& bgr, const ScratchDir& dir) {
  write_png(bgr, dir / "image.png");
  std::vector<std::uint8_t> rgb;
  for (int r = 0; r < bgr.rows; ++r)
    for (int c = 0; c < bgr.cols; ++c) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(r, c);
      rgb.insert(rgb.end(), {p[2], p[1], p[0]});
    }
  write_npy(dir / "rgb.npy",
            make_npy(NpyType::kUint8,
                     {static_cast<std::size_t>(bgr.rows), static_cast<std::size_t>(bgr.cols), 3},
                     rgb.data()));
  const testing::CommandResult result = testing::run_python(
      kDecodeAndCompare, testing::shell_quote((dir / "image.png").string()) + " " +
                             testing::shell_quote((dir / "rgb.npy").string()));
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return result.out;
}

std::size_t idat_size(const std::string& checker_output) {
  return std::stoul(checker_output.substr(checker_output.find("idat ") + 5));
}

TEST(PngFile, NoiseWithoutRunsDecodesExactly) {
  ScratchDir dir;
  cv::Mat noise(23, 37, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  EXPECT_EQ(write_and_decode(noise, dir).rfind("same\n", 0), 0u);
}

TEST(PngFile, LongRunsDecodeExactlyAndCompressAway) {
  ScratchDir dir;
  // Rows of one colour far longer than deflate's longest match (258 bytes), and stripes of
  // others (runs of one pixel's bytes, 3 back, where its bytes differ).
  cv::Mat image(40, 700, CV_8UC3, cv::Scalar(250, 250, 250));
  image.rowRange(10, 12).setTo(cv::Scalar(10, 200, 30));
  image.row(20).setTo(cv::Scalar(1, 2, 3));
  const std::string out = write_and_decode(image, dir);
  EXPECT_EQ(out.rfind("same\n", 0), 0u) << out;
  EXPECT_LT(idat_size(out), image.total() * 3 / 50) << out;  // under 2% of the raw bytes
}

TEST(PngFile, SkewedBytesNeedingCodesOverFifteenBitsDecodeExactly) {
  ScratchDir dir;
  // Byte value k appears Fibonacci(k + 1) times, k = 0..24, shuffled, in three rows with black
  // rows between them: the Up filter leaves those bytes as they are, and their negatives in the
  // black rows. Huffman's code for such frequencies is over 20 bits deep; deflate allows 15.
  std::vector<std::uint8_t> bytes;
  for (std::uint64_t k = 0, a = 1, b = 1; k < 25; ++k, b += a, a = b - a)
    bytes.insert(bytes.end(), a, static_cast<std::uint8_t>(3 + 5 * k));
  const int width = static_cast<int>((bytes.size() + 8) / 9);  // three rows of 3 bytes a pixel
  bytes.resize(9 * static_cast<std::size_t>(width), bytes.back());
  std::mt19937 random(3);
  std::shuffle(bytes.begin(), bytes.end(), random);
  cv::Mat image(5, width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < width; ++c) {
      const std::uint8_t* p = &bytes[3 * (static_cast<std::size_t>(r) * width + c)];
      image.at<cv::Vec3b>(2 * r, c) = cv::Vec3b(p[2], p[1], p[0]);  // R, G, B = p[0], p[1], p[2]
    }
  EXPECT_EQ(write_and_decode(image, dir).rfind("same\n", 0), 0u);
}

TEST(PngFile, OnePixelDecodesExactly) {
  ScratchDir dir;
  const cv::Mat pixel(1, 1, CV_8UC3, cv::Scalar(3, 2, 1));
  EXPECT_EQ(write_and_decode(pixel, dir).rfind("same\n", 0), 0u);
}

TEST(PngFile, ImageBeyondPngsOfCairoIsAnErrorNamingTheFile) {
  ScratchDir dir;
  const cv::Mat wide(1, 40000, CV_8UC3, cv::Scalar(0, 0, 0));
  testing::expect_file_error([&] { write_png(wide, dir / "wide.png"); }, dir / "wide.png",
                             "40000 x 1 px image: at most 32767 px a side");
  EXPECT_FALSE(std::filesystem::exists(dir / "wide.png"));
}

}  // namespace
}  // namespace graspscope::overlays
