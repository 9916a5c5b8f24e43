// depth.npy files read for a camera: NaN as no return (0), and the errors naming the file for
// another dtype, another size (with what sets the size) and depths that are not metres.
#include "graspscope/render/depth_image_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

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
  const std::vector<double> doubles(6, 0.5);
  write_npy(dir / "f64.npy", make_npy(NpyType::kFloat64, {2, 3}, doubles.data()));
  testing::expect_file_error([&] { read_depth_image(dir / "f64.npy", camera(3, 2), "h"); },
                             dir / "f64.npy", "expected a float32 H x W depth image in metres");
  write_depth(dir / "small.npy", std::vector<float>(6, 0.5f), 3, 2);
  testing::expect_file_error(
      [&] { read_depth_image(dir / "small.npy", camera(4, 2), "give --width"); }, dir / "small.npy",
      "the image is 3 x 2 pixels, the camera's 4 x 2 (give --width)");
  for (const float bad : {-0.1f, std::numeric_limits<float>::infinity()}) {
    write_depth(dir / "bad.npy", {0.5f, bad, 0.5f, 0.5f, 0.5f, 0.5f}, 3, 2);
    testing::expect_file_error([&] { read_depth_image(dir / "bad.npy", camera(3, 2), "h"); },
                               dir / "bad.npy", "depth values must be metres >= 0");
  }
}

}  // namespace
}  // namespace graspscope::render
