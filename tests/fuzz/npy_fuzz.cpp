// Fuzz target: the NPY decoder (header dict, dtypes, byte orders, Fortran order).
#include "fuzz_support.hpp"
#include "graspscope/core/npy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  graspscope::fuzz::refuse_only_with_error([&] {
    const auto array = graspscope::decode_npy(graspscope::fuzz::as_text(data, size), "fuzz.npy");
    graspscope::npy_as_doubles(array);
  });
  return 0;
}
