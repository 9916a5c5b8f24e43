// Fuzz target: scene files (YAML), as sample reads them.
#include "fuzz_support.hpp"
#include "graspscope/sessions/scene_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path =
      graspscope::fuzz::scratch_file("scene.yaml", graspscope::fuzz::as_text(data, size));
  graspscope::fuzz::refuse_only_with_error([&] { graspscope::sessions::read_scene_file(path); });
  return 0;
}
