// Fuzz target: autolab_core .tf rigid transforms (text).
#include "fuzz_support.hpp"
#include "graspscope/render/rigid_transform.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path =
      graspscope::fuzz::scratch_file("camera.tf", graspscope::fuzz::as_text(data, size));
  graspscope::fuzz::refuse_only_with_error([&] { graspscope::render::read_transform(path); });
  return 0;
}
