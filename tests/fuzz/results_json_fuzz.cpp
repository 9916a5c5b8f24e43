// Fuzz target: results.json as figure reads it.
#include "fuzz_support.hpp"
#include "graspscope/export/saved_session.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path =
      graspscope::fuzz::scratch_file("results.json", graspscope::fuzz::as_text(data, size));
  graspscope::fuzz::refuse_only_with_error(
      [&] { graspscope::exporting::read_saved_session(path); });
  return 0;
}
