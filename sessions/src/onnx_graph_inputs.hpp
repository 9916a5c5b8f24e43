// The inputs an ONNX model's graph declares, read from the .onnx protobuf itself (OpenCV 4.6's
// Net has no way to list its inputs): ModelProto.graph (7) -> GraphProto.input (11) less
// .initializer (5), since an input with an initializer is a weight, not a network input (OpenCV's
// importer skips those too). A minimal wire-format reader; private to the network scorer.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

class GRASPSCOPE_SESSIONS_INTERNAL MalformedProto : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct GraphInput {
  std::string name;
  int elem_type = 0;                              // TensorProto.DataType; 0 = not given, 1 = FLOAT
  std::optional<std::vector<std::int64_t>> dims;  // -1: not fixed (dim_param or nothing)
  bool named_batch = false;                       // dimension 0 is a symbol (dim_param), e.g. "N"
};

// The graph's inputs less its initializers, in graph order. Throws MalformedProto for broken
// bytes, Error naming path for a protobuf that is not a model or an initializer whose dims do not
// match its data (OpenCV would read past it), whose data type is unknown or whose data is in an
// external file.
GRASPSCOPE_SESSIONS_INTERNAL std::vector<GraphInput> graph_inputs(
    std::string_view model, const std::filesystem::path& path);

}  // namespace graspscope::sessions
