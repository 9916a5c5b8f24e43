// Fuzz target: depth images (.npy, .png) as sample reads them.
#include "fuzz_support.hpp"
#include "graspscope/render/depth_image_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kNames[] = {"depth.npy", "depth.png"};
  const auto path = graspscope::fuzz::scratch_file_named(kNames, data, size);
  graspscope::render::CameraIntrinsics k;
  k.width = 8;
  k.height = 6;
  k.fx = k.fy = 10;
  k.cx = 3.5;
  k.cy = 2.5;
  graspscope::fuzz::refuse_only_with_error(
      [&] { graspscope::render::read_depth_image(path, k, "fuzz"); });
  graspscope::fuzz::refuse_only_with_error([&] { graspscope::render::read_mask_image(path, k); });
  return 0;
}
