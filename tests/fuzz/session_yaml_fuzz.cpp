// Fuzz target: session files (YAML, every key validated).
#include "fuzz_support.hpp"
#include "graspscope/sessions/session_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path =
      graspscope::fuzz::scratch_file("session.yaml", graspscope::fuzz::as_text(data, size));
  graspscope::fuzz::refuse_only_with_error([&] { graspscope::sessions::read_session_file(path); });
  return 0;
}
