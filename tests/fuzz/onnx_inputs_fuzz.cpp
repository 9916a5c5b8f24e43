// Fuzz target: the ONNX graph-input reader (a hand-written protobuf reader) and its initializer
// checks.
#include "fuzz_support.hpp"
#include "onnx_graph_inputs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  graspscope::fuzz::refuse_only_with_error([&] {
    try {
      graspscope::sessions::graph_inputs(graspscope::fuzz::as_text(data, size), "fuzz.onnx");
    } catch (const graspscope::sessions::MalformedProto&) {
    }
  });
  return 0;
}
