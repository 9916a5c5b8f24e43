#include "mesh_header_check.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "graspscope/core/error.hpp"

namespace graspscope::render {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kMaxHeaderBytes = 1 << 16;

std::string read_prefix(const fs::path& path, std::size_t bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string prefix(bytes, '\0');
  in.read(prefix.data(), static_cast<std::streamsize>(bytes));
  prefix.resize(static_cast<std::size_t>(in.gcount()));
  return prefix;
}

std::size_t scalar_size(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" ||
      type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

void check_ply(const fs::path& path, std::uintmax_t file_size) {
  const std::string prefix = read_prefix(path, kMaxHeaderBytes);
  const auto end = prefix.find("end_header");
  if (prefix.rfind("ply", 0) != 0) return;  // let the importer report the bad magic
  if (end == std::string::npos) throw_file_error(path, "PLY header has no end_header line");
  const auto body_start = prefix.find('\n', end);
  const std::uintmax_t body = body_start == std::string::npos ? 0 : file_size - (body_start + 1);

  std::istringstream header(prefix.substr(0, end));
  std::string line;
  bool binary = false;
  struct Element {
    std::string name;
    std::uintmax_t count = 0;
    std::uintmax_t min_bytes = 0;
  };
  std::vector<Element> elements;
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "format") {
      std::string format;
      words >> format;
      binary = format.rfind("binary", 0) == 0;
    } else if (keyword == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      if (count.empty() || count.size() > 18 ||
          count.find_first_not_of("0123456789") != std::string::npos)
        throw_file_error(path, "PLY element '" + e.name + "' has a bad count '" + count + "'");
      e.count = std::stoull(count);
      elements.push_back(e);
    } else if (keyword == "property" && !elements.empty()) {
      std::string type;
      words >> type;
      // A list needs at least its count; an ASCII value at least one digit and a separator.
      std::size_t size = scalar_size(type);
      if (type == "list") {
        // A face lists at least three vertex indices; other lists may be empty.
        std::string count_type, item_type, name;
        words >> count_type >> item_type >> name;
        const bool polygon = name == "vertex_indices" || name == "vertex_index";
        size = scalar_size(count_type) + (polygon ? 3 * scalar_size(item_type) : 0);
        elements.back().min_bytes += binary ? std::max<std::size_t>(size, 1) : (polygon ? 8 : 2);
        continue;
      }
      elements.back().min_bytes += binary ? std::max<std::size_t>(size, 1) : 2;
    }
  }
  std::uintmax_t needed = 0;
  for (const auto& e : elements) {
    if (e.min_bytes != 0 && e.count > (UINTMAX_MAX - needed) / e.min_bytes)
      throw_file_error(path, "PLY header claims an impossible number of '" + e.name + "' elements");
    needed += e.count * e.min_bytes;
    if (needed > body) {
      throw_file_error(path, "PLY header claims " + std::to_string(e.count) + " '" + e.name +
                                 "' elements, more than the file's " + std::to_string(body) +
                                 " data bytes can hold (truncated file?)");
    }
  }
}

void check_off(const fs::path& path, std::uintmax_t file_size) {
  const std::string prefix = read_prefix(path, kMaxHeaderBytes);
  std::istringstream in(prefix);
  std::string magic;
  in >> magic;
  if (magic.size() < 3 || magic.compare(magic.size() - 3, 3, "OFF") != 0) return;
  // Skip comment lines between the magic and the counts.
  std::string token;
  std::vector<std::uintmax_t> counts;
  while (counts.size() < 3 && in >> token) {
    if (token[0] == '#') {
      std::getline(in, token);
      continue;
    }
    if (token.size() > 18 || token.find_first_not_of("0123456789") != std::string::npos)
      throw_file_error(path, "OFF header has a bad element count '" + token + "'");
    counts.push_back(std::stoull(token));
  }
  if (counts.size() < 2) throw_file_error(path, "OFF header has no vertex and face counts");
  // Each vertex needs at least "0 0 0\n", each face "3 0 0 0\n".
  const std::uintmax_t needed = counts[0] * 6 + counts[1] * 8;
  if (counts[0] > file_size || counts[1] > file_size || needed > file_size) {
    throw_file_error(path, "OFF header claims " + std::to_string(counts[0]) + " vertices and " +
                               std::to_string(counts[1]) + " faces, more than the file's " +
                               std::to_string(file_size) + " bytes can hold (truncated file?)");
  }
}

void check_stl(const fs::path& path, std::uintmax_t file_size) {
  const std::string prefix = read_prefix(path, 84);
  if (prefix.size() < 84) {
    if (prefix.rfind("solid", 0) == 0) return;  // a tiny ASCII STL
    throw_file_error(path, "too short for an STL file (" + std::to_string(file_size) + " bytes)");
  }
  std::uint32_t count = 0;
  std::memcpy(&count, prefix.data() + 80, 4);
  if (84 + 50 * static_cast<std::uintmax_t>(count) == file_size) return;  // a complete binary STL
  if (prefix.rfind("solid", 0) == 0) return;                              // ASCII STL
  throw_file_error(path, "binary STL header claims " + std::to_string(count) + " triangles (" +
                             std::to_string(84 + 50 * std::uintmax_t{count}) +
                             " bytes) but the file has " + std::to_string(file_size) +
                             " bytes (truncated file?)");
}

}  // namespace

std::string lowercase_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void check_mesh_header(const fs::path& path) {
  // The importer recognises PLY and OFF by their first bytes whatever the extension, so they are
  // recognised the same way here; binary STL has no magic and is known by its extension.
  const std::uintmax_t size = fs::file_size(path);
  const std::string head = read_prefix(path, 16);
  std::istringstream first_word(head);
  std::string magic;
  first_word >> magic;
  if (head.rfind("ply", 0) == 0) {
    check_ply(path, size);
  } else if (magic.size() >= 3 && magic.compare(magic.size() - 3, 3, "OFF") == 0) {
    check_off(path, size);
  } else if (lowercase_extension(path) == ".stl") {
    check_stl(path, size);
  }
}

}  // namespace graspscope::render
