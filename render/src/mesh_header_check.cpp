#include "mesh_header_check.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "graspscope/core/atomic_file.hpp"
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
  // The importer waits forever for the line's end.
  if (body_start == std::string::npos) throw_file_error(path, "PLY end_header line has no newline");
  const std::uintmax_t body = file_size - (body_start + 1);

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

// OFF is read whole: the importer clamps a face index beyond the vertices to the last vertex
// instead of refusing it, so the faces are checked here.
void check_off(const fs::path& path, std::uintmax_t file_size) {
  const std::string text = read_file(path);
  std::istringstream lines(text);
  std::string line;
  std::size_t line_number = 0;
  // The next line that holds something, as words; false at the end.
  auto next_words = [&](std::vector<std::string>& words) {
    while (std::getline(lines, line)) {
      ++line_number;
      const auto comment = line.find('#');
      if (comment != std::string::npos) line.resize(comment);
      std::istringstream in(line);
      words.clear();
      for (std::string w; in >> w;) words.push_back(w);
      if (!words.empty()) return true;
    }
    return false;
  };
  auto count = [&](const std::string& token, const char* what) -> std::uintmax_t {
    if (token.size() > 18 || token.find_first_not_of("0123456789") != std::string::npos)
      throw_file_error(path, "OFF line " + std::to_string(line_number) + ": bad " + what + " '" +
                                 token.substr(0, 20) + "'");
    return std::stoull(token);
  };
  std::vector<std::string> words;
  if (!next_words(words)) return;
  const std::string magic = words.front();
  if (magic.size() < 3 || magic.compare(magic.size() - 3, 3, "OFF") != 0) return;
  std::vector<std::uintmax_t> counts;
  for (std::size_t i = 1; i < words.size() && counts.size() < 3; ++i)
    counts.push_back(count(words[i], "element count"));
  while (counts.size() < 2 && next_words(words)) {
    for (std::size_t i = 0; i < words.size() && counts.size() < 3; ++i)
      counts.push_back(count(words[i], "element count"));
  }
  if (counts.size() < 2) throw_file_error(path, "OFF header has no vertex and face counts");
  // Each vertex needs at least "0 0 0\n", each face "3 0 0 0\n".
  const std::uintmax_t vertices = counts[0], faces = counts[1];
  if (vertices > file_size || faces > file_size || vertices * 6 + faces * 8 > file_size) {
    throw_file_error(path, "OFF header claims " + std::to_string(vertices) + " vertices and " +
                               std::to_string(faces) + " faces, more than the file's " +
                               std::to_string(file_size) + " bytes can hold (truncated file?)");
  }
  for (std::uintmax_t v = 0; v < vertices; ++v) {
    if (!next_words(words) || words.size() < 3)
      throw_file_error(path, "OFF vertex " + std::to_string(v) + " is missing or has fewer than " +
                                 "three coordinates (line " + std::to_string(line_number) + ")");
  }
  for (std::uintmax_t f = 0; f < faces; ++f) {
    if (!next_words(words))
      throw_file_error(path, "OFF face " + std::to_string(f) + " is missing (truncated file?)");
    const std::uintmax_t corners = count(words[0], "corner count");
    if (corners + 1 > words.size())
      throw_file_error(path, "OFF face " + std::to_string(f) + " (line " +
                                 std::to_string(line_number) + ") lists fewer vertices than " +
                                 std::to_string(corners));
    for (std::uintmax_t k = 1; k <= corners; ++k) {
      if (count(words[k], "vertex index") >= vertices)
        throw_file_error(path, "OFF face " + std::to_string(f) + " (line " +
                                   std::to_string(line_number) + ") refers to vertex " + words[k] +
                                   ", beyond the file's " + std::to_string(vertices) + " vertices");
    }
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
