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

  // One value of a packed repeated varint field.
  bool next_varint(ProtoField& field) {
    if (pos_ == data_.size()) return false;
    field = ProtoField{};
    field.varint = varint();
    return true;
  }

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

// Bytes per element of TensorProto.DataType; 0 for STRING (8) and unknown types.
std::size_t element_size(std::uint64_t data_type) {
  switch (data_type) {
    case 2:
    case 3:
    case 9:  // uint8, int8, bool
      return 1;
    case 4:
    case 5:
    case 10:
    case 16:  // uint16, int16, float16, bfloat16
      return 2;
    case 1:
    case 6:
    case 12:  // float, int32, uint32
      return 4;
    case 7:
    case 11:
    case 13:
    case 14:  // int64, double, uint64, complex64
      return 8;
    case 15:  // complex128
      return 16;
    default:
      return 0;
  }
}

// The number of varints in a packed field.
std::size_t varint_count(std::string_view packed) {
  return static_cast<std::size_t>(std::count_if(packed.begin(), packed.end(), [](char c) {
    return (static_cast<std::uint8_t>(c) & 0x80) == 0;
  }));
}

// An initializer (TensorProto) whose dims claim more or fewer elements than its data holds makes
// OpenCV's importer read past its buffer; such a model is refused before OpenCV sees it.
void check_initializer(std::string_view tensor, const std::filesystem::path& path) {
  std::string name;
  std::uint64_t data_type = 0, elements = 1, location = 0;
  bool overflow = false;
  std::optional<std::size_t> raw_bytes;
  std::size_t typed = 0;  // values in float_data, int32_data, int64_data, double_data, uint64_data
  ProtoReader reader(tensor);
  auto add_dim = [&](std::uint64_t dim) {
    if (static_cast<std::int64_t>(dim) < 0 || (dim != 0 && elements > (1ull << 40) / dim))
      overflow = true;
    else
      elements *= dim;
  };
  for (ProtoField f; reader.next(f);) {
    if (f.number == 1 && f.wire_type == 0) add_dim(f.varint);
    if (f.number == 1 && f.wire_type == 2) {
      ProtoReader packed(f.bytes);
      for (ProtoField d; packed.next_varint(d);) add_dim(d.varint);
    }
    if (f.number == 2 && f.wire_type == 0) data_type = f.varint;
    if (f.number == 8 && f.wire_type == 2) name = std::string(f.bytes);
    if (f.number == 9 && f.wire_type == 2) raw_bytes = f.bytes.size();
    if (f.number == 14 && f.wire_type == 0) location = f.varint;
    if (f.number == 4) typed += f.wire_type == 2 ? f.bytes.size() / 4 : 1;
    if (f.number == 10) typed += f.wire_type == 2 ? f.bytes.size() / 8 : 1;
    if (f.number == 5 || f.number == 7 || f.number == 11)
      typed += f.wire_type == 2 ? varint_count(f.bytes) : 1;
  }
  const std::string which = "initializer '" + name.substr(0, 64) + "'";
  if (location != 0) throw_file_error(path, which + " keeps its data in an external file");
  if (data_type == 8) return;  // strings: not numbers, OpenCV refuses them itself
  const std::size_t size = element_size(data_type);
  if (size == 0)
    throw_file_error(path, which + " has an unknown data type " + std::to_string(data_type));
  if (overflow) throw_file_error(path, which + " has impossible dims");
  const bool complex = data_type == 14 || data_type == 15;
  const std::uint64_t expected = raw_bytes ? elements * size : elements * (complex ? 2 : 1);
  const std::uint64_t held = raw_bytes ? *raw_bytes : typed;
  if (expected != held)
    throw_file_error(
        path, which + ": its dims claim " + std::to_string(elements) +
                  " elements, its data holds " +
                  (raw_bytes ? std::to_string(held) + " bytes" : std::to_string(held) + " values"));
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
    if (field.number == 1) {
      // NodeProto.attribute (5) -> AttributeProto.t (5), .tensors (10): a Constant's value.
      ProtoReader node(field.bytes);
      for (ProtoField attribute; node.next(attribute);) {
        if (attribute.number != 5 || attribute.wire_type != 2) continue;
        ProtoReader parts(attribute.bytes);
        for (ProtoField part; parts.next(part);) {
          if ((part.number == 5 || part.number == 10) && part.wire_type == 2)
            check_initializer(part.bytes, path);
        }
      }
    } else if (field.number == 11) {
      inputs.push_back(parse_value_info(field.bytes));
    } else if (field.number == 5) {
      check_initializer(field.bytes, path);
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
