#include "onnx_graph_inputs.hpp"

#include <algorithm>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {
namespace {

struct ProtoField {
  std::uint64_t number = 0;
  int wire_type = 0;
  std::uint64_t varint = 0;  // wire type 0
  std::string_view bytes;    // wire type 2
};

class ProtoReader {
 public:
  explicit ProtoReader(std::string_view data) : data_(data) {}

  bool next(ProtoField& field) {
    if (pos_ == data_.size()) return false;
    const std::uint64_t key = varint();
    field = ProtoField{};
    field.number = key >> 3;
    field.wire_type = static_cast<int>(key & 7);
    if (field.number == 0) throw MalformedProto("field number 0");
    switch (field.wire_type) {
      case 0:
        field.varint = varint();
        break;
      case 1:
        skip(8);
        break;
      case 2: {
        const std::uint64_t size = varint();
        if (size > data_.size() - pos_) throw MalformedProto("a field runs past the end");
        field.bytes = data_.substr(pos_, size);
        pos_ += size;
        break;
      }
      case 5:
        skip(4);
        break;
      default:
        throw MalformedProto("wire type " + std::to_string(field.wire_type));
    }
    return true;
  }

 private:
  std::uint64_t varint() {
    std::uint64_t value = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (pos_ == data_.size()) throw MalformedProto("a number runs past the end");
      const auto byte = static_cast<std::uint8_t>(data_[pos_++]);
      value |= static_cast<std::uint64_t>(byte & 0x7f) << shift;
      if ((byte & 0x80) == 0) return value;
    }
    throw MalformedProto("a number longer than 10 bytes");
  }
  void skip(std::size_t size) {
    if (size > data_.size() - pos_) throw MalformedProto("a field runs past the end");
    pos_ += size;
  }

  std::string_view data_;
  std::size_t pos_ = 0;
};

// The last occurrence of a length-delimited field (protobuf's rule for a repeated singular field).
std::optional<std::string_view> find_bytes(std::string_view message, std::uint64_t number) {
  std::optional<std::string_view> found;
  ProtoReader reader(message);
  for (ProtoField field; reader.next(field);) {
    if (field.number == number && field.wire_type == 2) found = field.bytes;
  }
  return found;
}

GraphInput parse_value_info(std::string_view value_info) {
  GraphInput input;
  ProtoReader reader(value_info);
  for (ProtoField field; reader.next(field);) {
    if (field.number == 1 && field.wire_type == 2) input.name = std::string(field.bytes);
  }
  // ValueInfoProto.type (2) -> TypeProto.tensor_type (1) -> elem_type (1), shape (2) -> dim (1)
  // -> dim_value (1).
  const auto type = find_bytes(value_info, 2);
  const auto tensor = type ? find_bytes(*type, 1) : std::nullopt;
  if (!tensor) return input;
  ProtoReader tensor_reader(*tensor);
  for (ProtoField field; tensor_reader.next(field);) {
    if (field.number == 1 && field.wire_type == 0) input.elem_type = static_cast<int>(field.varint);
  }
  const auto shape = find_bytes(*tensor, 2);
  if (!shape) return input;
  input.dims.emplace();
  ProtoReader shape_reader(*shape);
  for (ProtoField dim; shape_reader.next(dim);) {
    if (dim.number != 1 || dim.wire_type != 2) continue;
    std::int64_t value = -1;
    ProtoReader dim_reader(dim.bytes);
    for (ProtoField part; dim_reader.next(part);) {
      if (part.number == 1 && part.wire_type == 0 && static_cast<std::int64_t>(part.varint) > 0)
        value = static_cast<std::int64_t>(part.varint);
      if (part.number == 2 && part.wire_type == 2 && input.dims->empty()) input.named_batch = true;
    }
    input.dims->push_back(value);
  }
  return input;
}

}  // namespace

std::vector<GraphInput> graph_inputs(std::string_view model, const std::filesystem::path& path) {
  const auto graph = find_bytes(model, 7);
  if (!graph) throw_file_error(path, "not an ONNX model (it has no graph)");
  std::vector<GraphInput> inputs;
  std::vector<std::string> initializers;
  ProtoReader reader(*graph);
  for (ProtoField field; reader.next(field);) {
    if (field.wire_type != 2) continue;
    if (field.number == 11) {
      inputs.push_back(parse_value_info(field.bytes));
    } else if (field.number == 5) {
      ProtoReader tensor(field.bytes);  // TensorProto.name (8)
      for (ProtoField part; tensor.next(part);) {
        if (part.number == 8 && part.wire_type == 2) initializers.emplace_back(part.bytes);
      }
    }
  }
  std::erase_if(inputs, [&](const GraphInput& input) {
    return std::find(initializers.begin(), initializers.end(), input.name) != initializers.end();
  });
  return inputs;
}

}  // namespace graspscope::sessions
