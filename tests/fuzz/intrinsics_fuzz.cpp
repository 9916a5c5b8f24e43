// Fuzz target: autolab_core .intr camera intrinsics (JSON).
#include "fuzz_support.hpp"
#include "graspscope/render/camera_intrinsics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path =
      graspscope::fuzz::scratch_file("camera.intr", graspscope::fuzz::as_text(data, size));
  graspscope::fuzz::refuse_only_with_error([&] { graspscope::render::read_intrinsics(path); });
  return 0;
}
