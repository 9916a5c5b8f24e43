// Fuzz target: scene.json as a render into the same folder reads it back for its stable poses.
#include "fuzz_support.hpp"
#include "graspscope/export/scene_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path =
      graspscope::fuzz::scratch_file("scene.json", graspscope::fuzz::as_text(data, size));
  graspscope::fuzz::refuse_only_with_error(
      [&] { graspscope::exporting::read_known_stable_poses(path); });
  return 0;
}
