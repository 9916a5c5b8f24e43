// Fuzz target: NPZ archives (minizip, then each member as NPY).
#include "fuzz_support.hpp"
#include "graspscope/core/npz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path =
      graspscope::fuzz::scratch_file("fuzz.npz", graspscope::fuzz::as_text(data, size));
  graspscope::fuzz::refuse_only_with_error([&] { graspscope::read_npz(path); });
  return 0;
}
