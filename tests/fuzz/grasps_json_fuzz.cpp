// Fuzz target: grasps.json as score reads it.
#include "fuzz_support.hpp"
#include "graspscope/sessions/grasp_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path =
      graspscope::fuzz::scratch_file("grasps.json", graspscope::fuzz::as_text(data, size));
  graspscope::fuzz::refuse_only_with_error([&] { graspscope::sessions::read_grasps_file(path); });
  return 0;
}
