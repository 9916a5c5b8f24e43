// Fuzz target: qualities.json.
#include "fuzz_support.hpp"
#include "graspscope/export/qualities_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path =
      graspscope::fuzz::scratch_file("qualities.json", graspscope::fuzz::as_text(data, size));
  graspscope::fuzz::refuse_only_with_error(
      [&] { graspscope::exporting::read_qualities_file(path); });
  return 0;
}
